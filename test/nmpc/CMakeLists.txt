# vpServoNMPC tests (internals are tested through the module's private headers) and a closed-loop dev tool.
vispnmpc_add_program(nmpc-closed-loop nmpcClosedLoopTool.cpp LIBS visp_nmpc vispnmpc_app)
vispnmpc_add_gtest(test_nmpc testNMPCModel.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(test_nmpc PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
vispnmpc_add_gtest(test_nmpc_multiple_shooting testNMPCMultipleShooting.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(test_nmpc_multiple_shooting PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
vispnmpc_add_gtest(test_servo_nmpc testServoNMPC.cpp LIBS visp_nmpc)
# The same behaviour tests (constraints, outage, bad input, tilt guard, ...) on the multiple-shooting transcription.
gtest_discover_tests(test_servo_nmpc TEST_PREFIX "MultipleShooting." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 ENVIRONMENT VISPNMPC_TEST_SHOOTING=multiple)
if(TARGET visp_quadrotor)
  vispnmpc_add_gtest(test_nmpc_simulator testNMPCSimulator.cpp LIBS visp_nmpc visp_quadrotor)
  if(TARGET visp_flight)
    # The gate regression flies the exact scenario-runner setup (vpQuadrotorNMPCController + vpQuadrotorScenario).
    target_link_libraries(test_nmpc_simulator PRIVATE visp_flight)
    target_compile_definitions(test_nmpc_simulator PRIVATE VISPNMPC_HAVE_FLIGHT)
  endif()
  # vpNMPCSolver and vpNMPCPlan (accessors against the stage geometry, warm start, the task's outage call).
  vispnmpc_add_gtest(test_nmpc_solver testNMPCSolver.cpp LIBS visp_nmpc visp_quadrotor)
  gtest_discover_tests(test_nmpc_simulator TEST_PREFIX "MultipleShooting." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 ENVIRONMENT VISPNMPC_TEST_SHOOTING=multiple)
endif()
# Per-stage target prediction (setTargetPrediction), both transcriptions.
vispnmpc_add_gtest(test_nmpc_target_prediction testNMPCTargetPrediction.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(test_nmpc_target_prediction PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
gtest_discover_tests(test_nmpc_target_prediction TEST_PREFIX "MultipleShooting." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 ENVIRONMENT VISPNMPC_TEST_SHOOTING=multiple)
# Every term of the optimal control problem against finite differences, in both transcriptions; per-term costs.
vispnmpc_add_gtest(test_nmpc_terms testNMPCTerms.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(test_nmpc_terms PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
# vpServoNMPCCamera (velocity-controlled camera): model vs vpSimulatorCamera, Jacobians vs finite differences, API.
vispnmpc_add_gtest(test_servo_nmpc_camera testServoNMPCCamera.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(test_servo_nmpc_camera PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
# The hard initial poses flown by vpServoNMPCCamera and the two classical vpServo controllers (doc/nmpc_camera.md).
vispnmpc_add_gtest(test_servo_nmpc_camera_hard_poses testServoNMPCCameraHardPoses.cpp LIBS visp_nmpc)
# The stage-wise single-shooting solver against the dense normal equations and ceres::Solve(); its allocation count.
vispnmpc_add_gtest(test_nmpc_horizon_lm testNMPCHorizonLM.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(test_nmpc_horizon_lm PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
# The stage-wise solver of vpServoNMPCCamera against the dense normal equations and ceres::Solve(); its allocations.
vispnmpc_add_gtest(test_nmpc_camera_lm testNMPCCameraLM.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(test_nmpc_camera_lm PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
