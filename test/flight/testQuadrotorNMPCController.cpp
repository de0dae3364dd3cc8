/*
 * vpQuadrotorNMPCController in the truth simulator: target-motion estimation, latency, bad-input behaviour.
 * GPL-2.0-or-later.
 */
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

namespace
{
vpFlightMetrics fly(const std::string &scenario, unsigned int latency, double duration,
                    const std::string &targetModel = "estimator")
{
  vpQuadrotorScenario sc(scenario);
  sc.set("latency_steps", std::to_string(latency));
  sc.set("duration", std::to_string(duration));
  sc.set("nmpc_target_model", targetModel);
  vpQuadrotorNMPCController nmpc(sc);
  return sc.metrics(sc.run(nmpc));
}
} // namespace

// A 2-step (100 ms) camera latency on the stationary approach: measured before the compensation the target left the
// image for 10 % of the steps (visible 0.90); with it, 0.993 (one or two steps of the first braking).
TEST(QuadrotorNMPCController, LatencyCompensationKeepsTheTargetVisible)
{
  const vpFlightMetrics m = fly("stationary", 2, 15.0);
  EXPECT_EQ(m.nanCommands, 0);
  EXPECT_GE(m.visibleFraction, 0.98);
  EXPECT_LT(m.finalRangeError, 0.1);
}

// The moving S path with a 1-step latency: the compensated controller keeps the target in view for the whole run.
TEST(QuadrotorNMPCController, MovingTargetWithLatency)
{
  const vpFlightMetrics m = fly("moving", 1, 10.0);
  EXPECT_EQ(m.nanCommands, 0);
  EXPECT_GE(m.visibleFraction, 0.99);
}

// The gate (a target reversing every 2.4 s), its motion never given to the controller: with the estimator's per-stage
// prediction the standoff is held better than with the low-passed velocity held constant over the horizon
// (measured on 12 s with the default camera, limits and weights: mean |r - r*| 0.70 vs 1.23 m, min range 0.97 vs
// 0.41 m).
TEST(QuadrotorNMPCController, EstimatorTracksTheReversingGate)
{
  const vpFlightMetrics est = fly("gate", 0, 12.0), lowpass = fly("gate", 0, 12.0, "lowpass");
  std::printf("gate, 12 s: range_error_mean_m estimator %.3f, lowpass %.3f; min range %.2f vs %.2f m\n",
              est.rangeErrorMean, lowpass.rangeErrorMean, est.minRange, lowpass.minRange);
  EXPECT_EQ(est.nanCommands, 0);
  EXPECT_LT(est.rangeErrorMean, 0.7 * lowpass.rangeErrorMean);
  EXPECT_GT(est.minRange, lowpass.minRange);
  EXPECT_GE(est.visibleFraction, 0.98);
}

// A measured bearing behind the camera is rejected before anything is stored.
TEST(QuadrotorNMPCController, BearingBehindTheCameraThrows)
{
  vpQuadrotorScenario sc("stationary");
  vpQuadrotorNMPCController nmpc(sc);
  vpQuadrotorObservation obs;
  obs.measurementValid = true;
  obs.bearing = vpColVector({0.0, 0.0, -1.0});
  obs.range = 5.0;
  obs.v_W = vpColVector(3, 0.0);
  obs.q_WB = vpQuaternionVector(0, 0, 0, 1);
  EXPECT_THROW(nmpc.computeCommand(obs, 0.0), vpException);
  EXPECT_FALSE(nmpc.estimator().isInitialised());
  obs.bearing = vpColVector({0.0, 0.0, 1.0});
  nmpc.computeCommand(obs, 0.0);
  EXPECT_TRUE(nmpc.estimator().isInitialised());
}

// A non-finite observation throws and leaves the controller usable: the next valid call returns a finite command.
TEST(QuadrotorNMPCController, BadObservationThrowsAndNextCallWorks)
{
  vpQuadrotorScenario sc("stationary");
  sc.set("latency_steps", "1");
  vpQuadrotorNMPCController nmpc(sc);
  vpQuadrotorObservation obs;
  obs.time = 0.0;
  obs.measurementValid = true;
  obs.bearing = vpColVector({0.0, 0.0, 1.0});
  obs.range = 19.9;
  obs.v_W = vpColVector(3, 0.0);
  obs.q_WB = vpQuaternionVector(0, 0, 0, 1);

  vpQuadrotorObservation bad = obs;
  bad.v_W[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(nmpc.computeCommand(bad, 0.0), vpException);
  bad = obs;
  bad.q_WB = vpQuaternionVector(0, 0, 0, 2); // not unit
  EXPECT_THROW(nmpc.computeCommand(bad, 0.0), vpException);
  bad = obs;
  bad.range = -1.0;
  EXPECT_THROW(nmpc.computeCommand(bad, 0.0), vpException);

  for (int k = 0; k < 3; ++k) {
    obs.time = 0.05 * k;
    const vpColVector u = nmpc.computeCommand(obs, obs.time);
    ASSERT_EQ(u.size(), 4u);
    for (unsigned int i = 0; i < 4; ++i)
      EXPECT_TRUE(std::isfinite(u[i]));
    EXPECT_GT(u[0], 0.0); // thrust pushes up
  }
}
