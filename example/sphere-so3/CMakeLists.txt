# Classical IBVS with the spherical feature vs. image points. Its ctest lives in test/sphere/.
vispnmpc_add_program(servoSimuSphereSO3FourPointsCamVelocity servoSimuSphereSO3FourPointsCamVelocity.cpp
  LIBS visp_sphere vispnmpc_app)
