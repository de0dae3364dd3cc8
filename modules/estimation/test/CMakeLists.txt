# Tests of the estimation module.
#   testTargetMotionEstimator: vpTargetMotionEstimator through its public API: consistency, process noise, accuracy
#     on the scenario targets, latency, outage, gating, bad input. The scenario targets come from visp_quadrotor.
#   testTargetEstimationParts: the internal parts of the estimator (modules/estimation/src), one file per part.
if(TARGET visp_estimation AND TARGET visp_quadrotor)
  vispnmpc_add_gtest(testTargetMotionEstimator testTargetMotionEstimator.cpp
    LIBS visp_estimation visp_quadrotor Eigen3::Eigen)
endif()
if(TARGET visp_estimation)
  vispnmpc_add_gtest(testTargetEstimationParts
    testTargetBearingRangeMeasurement.cpp
    testTargetInteractingModels.cpp
    testTargetModelBank.cpp
    testTargetProcessModel.cpp
    testTargetStateHistory.cpp
    LIBS visp_estimation Eigen3::Eigen)
  target_include_directories(testTargetEstimationParts PRIVATE ${CMAKE_SOURCE_DIR}/modules/estimation/src)
endif()
