# Classical IBVS with the spherical feature vs. image points. Its ctest lives in modules/sphere/test/.
vispnmpc_add_program(servoSimuSphereSO3FourPointsCamVelocity servoSimuSphereSO3FourPointsCamVelocity.cpp
  LIBS visp_sphere vispnmpc_app)
# The same initial pose flown by vpServoNMPCCamera and the two classical controllers. Its ctest: modules/sphere/test/.
vispnmpc_add_program(servoSimuSphereSO3FourPointsNMPCCamVelocity servoSimuSphereSO3FourPointsNMPCCamVelocity.cpp
  LIBS visp_nmpc visp_sphere vispnmpc_app)
