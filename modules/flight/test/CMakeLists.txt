# The NMPC behind the simulator's controller interface (module visp_flight).
if(TARGET visp_flight)
  vispnmpc_add_gtest(testQuadrotorNMPCController testQuadrotorNMPCController.cpp LIBS visp_flight)
endif()
if(TARGET visp_flight)
  vispnmpc_add_gtest(testQuadrotorControllerFactory testQuadrotorControllerFactory.cpp LIBS visp_flight)
endif()
