# Tests of the quadrotor simulator, camera model, targets, metrics, IBVS baseline and the scenario runner.
if(TARGET visp_quadrotor)
  vispnmpc_add_gtest(test-quadrotor-simulator testQuadrotorSimulator.cpp LIBS visp_quadrotor)
  vispnmpc_add_gtest(test-quadrotor-camera testSimulatedCamera.cpp LIBS visp_quadrotor)
  vispnmpc_add_gtest(test-quadrotor-metrics testFlightMetrics.cpp LIBS visp_quadrotor)
  vispnmpc_add_gtest(test-quadrotor-ibvs testQuadrotorIbvs.cpp LIBS visp_quadrotor)
  if(TARGET tutorial-nmpc-quadrotor)
    add_test(NAME quadrotor-runner-stationary
      COMMAND ${CMAKE_COMMAND} -DRUNNER=$<TARGET_FILE:tutorial-nmpc-quadrotor> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/runner-out
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_runner.cmake)
    set_tests_properties(quadrotor-runner-stationary PROPERTIES TIMEOUT 60)
    add_test(NAME quadrotor-runner-apriltag
      COMMAND ${CMAKE_COMMAND} -DRUNNER=$<TARGET_FILE:tutorial-nmpc-quadrotor> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/runner-at
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_runner_apriltag.cmake)
    set_tests_properties(quadrotor-runner-apriltag PROPERTIES TIMEOUT 120)
  endif()
endif()

# Speed of the simulator (not a test): a 20 s flight of each scenario with the IBVS baseline.
if(TARGET visp_quadrotor AND VISPNMPC_BUILD_BENCHMARKS AND TARGET benchmark::benchmark)
  vispnmpc_add_program(bench-quadrotor-simulator benchQuadrotorSimulator.cpp LIBS visp_quadrotor benchmark::benchmark)
endif()
