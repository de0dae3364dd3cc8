# Tests of the estimation module.
#   testTargetMotionEstimator: vpTargetMotionEstimator through its public API against independent truths, one file per
#     topic: consistency (Monte-Carlo NEES / NIS, discretisation), prediction, simulated flights (the scenario targets
#     of visp_quadrotor seen by vpCameraSensorModel), exact replays (latency, gating, bad input, allocations) and the
#     default configuration; the shared truths and flights in targetMotionTestSupport.
#   testTargetEstimationParts: the internal parts of the estimator (modules/estimation/src), one file per part.
if(TARGET visp_estimation AND TARGET visp_quadrotor)
  vispnmpc_add_gtest(testTargetMotionEstimator
    targetMotionTestSupport.cpp
    testTargetMotionEstimatorConsistency.cpp
    testTargetMotionEstimatorDefaults.cpp
    testTargetMotionEstimatorPrediction.cpp
    testTargetMotionEstimatorReplays.cpp
    testTargetMotionEstimatorScenarios.cpp
    LIBS visp_estimation visp_quadrotor vispnmpc_test_allocation Eigen3::Eigen)
endif()
if(TARGET visp_estimation)
  vispnmpc_add_gtest(testTargetEstimationParts
    testTargetBearingRangeMeasurement.cpp
    testTargetFrequencyFit.cpp
    testTargetInteractingModels.cpp
    testTargetModelBank.cpp
    testTargetProcessModel.cpp
    testTargetStateHistory.cpp
    LIBS visp_estimation Eigen3::Eigen)
  target_include_directories(testTargetEstimationParts PRIVATE ${CMAKE_SOURCE_DIR}/modules/estimation/src)
endif()
