# vpServoNMPC tests (internals are tested through the module's private headers). The closed-loop development tool
# built on nmpcClosedLoop.h is apps/nmpc-closed-loop/.
vispnmpc_add_gtest(testNMPCModel testNMPCModel.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(testNMPCModel PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
# The behaviour tests (constraints, outage, bad input, tilt guard, ...) run on both solvers: TEST_P over the solver
# (nmpcSolverParam.h), named Suite.Test/Stagewise and Suite.Test/Ceres.
vispnmpc_add_gtest(testServoNMPC testServoNMPC.cpp LIBS visp_nmpc vispnmpc_app)
# The setters of vpServoNMPC and vpNMPCSolver, each by its effect on the plan.
vispnmpc_add_gtest(testServoNMPCSetters testServoNMPCSetters.cpp LIBS visp_nmpc)
if(TARGET visp_quadrotor)
  vispnmpc_add_gtest(testNMPCSimulator testNMPCSimulator.cpp LIBS visp_nmpc visp_quadrotor)
  if(TARGET visp_flight)
    # The gate regression flies the exact scenario-runner setup (vpQuadrotorNMPCController + vpQuadrotorScenario).
    target_link_libraries(testNMPCSimulator PRIVATE visp_flight)
    target_compile_definitions(testNMPCSimulator PRIVATE VISPNMPC_HAVE_FLIGHT)
  endif()
  # Offset-free tracking: the disturbance estimate against a truth vehicle with a thrust gain mismatch.
  vispnmpc_add_gtest(testNMPCDisturbance testNMPCDisturbance.cpp LIBS visp_nmpc visp_quadrotor)
  # vpNMPCSolver and vpNMPCPlan (accessors against the stage geometry, warm start, the task's outage call).
  vispnmpc_add_gtest(testNMPCSolver testNMPCSolver.cpp LIBS visp_nmpc visp_quadrotor)
endif()
# Per-stage target prediction (setTargetPrediction), both solvers.
vispnmpc_add_gtest(testNMPCTargetPrediction testNMPCTargetPrediction.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(testNMPCTargetPrediction PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
# Every term of the optimal control problem against finite differences, in the horizon block; per-term costs.
vispnmpc_add_gtest(testNMPCTerms testNMPCTerms.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(testNMPCTerms PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
# vpServoNMPCCamera (velocity-controlled camera): model vs vpSimulatorCamera, Jacobians vs finite differences, API.
vispnmpc_add_gtest(testServoNMPCCamera testServoNMPCCamera.cpp LIBS visp_nmpc Ceres::ceres Eigen3::Eigen)
target_include_directories(testServoNMPCCamera PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
# The hard initial poses flown by vpServoNMPCCamera and the two classical vpServo controllers (doc/nmpc_camera.md).
vispnmpc_add_gtest(testServoNMPCCameraHardPoses testServoNMPCCameraHardPoses.cpp LIBS visp_nmpc vispnmpc_app)
# The stage-wise single-shooting solver against the dense normal equations and ceres::Solve(); its allocation count.
vispnmpc_add_gtest(testNMPCHorizonLM testNMPCHorizonLM.cpp
  LIBS visp_nmpc Ceres::ceres Eigen3::Eigen vispnmpc_test_allocation)
target_include_directories(testNMPCHorizonLM PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
# The stage-wise solver of vpServoNMPCCamera against the dense normal equations and ceres::Solve(); its allocations.
vispnmpc_add_gtest(testNMPCCameraLM testNMPCCameraLM.cpp
  LIBS visp_nmpc Ceres::ceres Eigen3::Eigen vispnmpc_test_allocation)
target_include_directories(testNMPCCameraLM PRIVATE ${CMAKE_SOURCE_DIR}/modules/nmpc/src)
# The tutorial (doc/tutorial-nmpc.md): its printed true range ends near r*.
if(TARGET tutorial-nmpc-sphere-so3)
  add_test(NAME tutorial-nmpc-sphere-so3
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:tutorial-nmpc-sphere-so3> -DDURATION=10
            -P ${CMAKE_CURRENT_SOURCE_DIR}/checkTutorialSphereSO3.cmake)
  set_tests_properties(tutorial-nmpc-sphere-so3 PROPERTIES TIMEOUT 120)
endif()
# vpServoNMPCTracking: outage counted from the last detection, the prediction gate, bad input.
vispnmpc_add_gtest(testServoNMPCTracking testServoNMPCTracking.cpp LIBS visp_nmpc)
