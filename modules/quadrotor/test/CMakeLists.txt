# Tests of the quadrotor simulator, camera model, targets, metrics, IBVS baseline and the scenario runner.
if(TARGET visp_quadrotor)
  vispnmpc_add_gtest(testQuadrotorSimulator testQuadrotorSimulator.cpp LIBS visp_quadrotor)
  vispnmpc_add_gtest(testCameraSensorModel testCameraSensorModel.cpp LIBS visp_quadrotor)
  vispnmpc_add_gtest(testFlightMetrics testFlightMetrics.cpp LIBS visp_quadrotor)
  vispnmpc_add_gtest(testQuadrotorIbvs testQuadrotorIbvs.cpp LIBS visp_quadrotor)
  if(TARGET tutorial-nmpc-quadrotor)
    add_test(NAME tutorial-nmpc-quadrotor-stationary
      COMMAND ${CMAKE_COMMAND} -DRUNNER=$<TARGET_FILE:tutorial-nmpc-quadrotor> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/runner-out
              -P ${CMAKE_CURRENT_SOURCE_DIR}/checkRunner.cmake)
    set_tests_properties(tutorial-nmpc-quadrotor-stationary PROPERTIES TIMEOUT 60)
    add_test(NAME tutorial-nmpc-quadrotor-apriltag
      COMMAND ${CMAKE_COMMAND} -DRUNNER=$<TARGET_FILE:tutorial-nmpc-quadrotor> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/runner-at
              -P ${CMAKE_CURRENT_SOURCE_DIR}/checkRunnerAprilTag.cmake)
    set_tests_properties(tutorial-nmpc-quadrotor-apriltag PROPERTIES TIMEOUT 120)
  endif()
endif()
