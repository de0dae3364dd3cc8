# Tests of the estimation module (vpTargetMotionEstimator): consistency, process noise, accuracy on the scenario
# targets, latency, outage, gating, bad input. The scenario targets come from visp_quadrotor.
if(TARGET visp_estimation AND TARGET visp_quadrotor)
  vispnmpc_add_gtest(testTargetMotionEstimator testTargetMotionEstimator.cpp
    LIBS visp_estimation visp_quadrotor Eigen3::Eigen)
endif()
