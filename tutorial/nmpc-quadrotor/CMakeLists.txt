# The tutorials of doc/tutorial-nmpc.md (one stationary-target flight, range and command printed per step) and
# doc/tutorial-nmpc-tracking.md (the moving gate followed with vpServoNMPCTracking).
if(TARGET visp_nmpc AND TARGET visp_quadrotor)
  vispnmpc_add_program(tutorial-nmpc-sphere-so3 tutorial-nmpc-sphere-so3.cpp LIBS visp_nmpc visp_quadrotor)
  vispnmpc_add_program(tutorial-nmpc-tracking tutorial-nmpc-tracking.cpp LIBS visp_nmpc visp_quadrotor)
endif()
