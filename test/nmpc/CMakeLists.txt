# vpServoNMPC tests (internals are tested through the module's private headers) and a closed-loop dev tool.
vispnmpc_add_program(nmpc-closed-loop nmpcClosedLoopTool.cpp LIBS visp_nmpc)
vispnmpc_add_gtest(test_nmpc testNMPCModel.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(test_nmpc PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
vispnmpc_add_gtest(test_servo_nmpc testServoNMPC.cpp LIBS visp_nmpc)
if(TARGET visp_quadrotor)
  vispnmpc_add_gtest(test_nmpc_simulator testNMPCSimulator.cpp LIBS visp_nmpc visp_quadrotor)
  if(TARGET visp_flight)
    # The gate regression flies the exact scenario-runner setup (vpQuadrotorNMPCController + vpQuadrotorScenario).
    target_link_libraries(test_nmpc_simulator PRIVATE visp_flight)
    target_compile_definitions(test_nmpc_simulator PRIVATE VISPNMPC_HAVE_FLIGHT)
  endif()
endif()
