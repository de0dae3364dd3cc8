/*
 * vpQuadrotorNMPCController in the truth simulator: target-motion estimation, latency, bad-input behaviour.
 * GPL-2.0-or-later.
 */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include <optional>

#include <visp3/core/vpException.h>
#include <visp3/core/vpMath.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

namespace {
// No wall-time cap: the flights must not depend on the machine load.
vpFlightMetrics fly(const std::string &scenario, unsigned int latency, double duration,
                    bool shareTargetVelocity = false)
{
  vpQuadrotorScenarioOptions so = vpQuadrotorScenarioOptions::preset(scenario);
  so.camera.latencySteps = latency;
  so.simulation.duration = duration;
  so.simulation.shareTargetVelocity = shareTargetVelocity;
  const vpQuadrotorScenario sc(so);
  vpServoNMPCTrackingConfig cfg;
  cfg.task.maxSolveTime = 1e3;
  vpQuadrotorNMPCController nmpc(sc, vpQuadrotorNMPCController::makeConfig(sc, cfg));
  return sc.metrics(sc.run(nmpc));
}
} // namespace

// A 2-step (100 ms) camera latency on the stationary approach: measured before the compensation the target left the
// image for 10 % of the steps (visible 0.90); with it, 0.993 (one or two steps of the first braking).
TEST(QuadrotorNMPCController, LatencyCompensationKeepsTheTargetVisible)
{
  const vpFlightMetrics m = fly("stationary", 2, 15.0);
  EXPECT_EQ(m.nanCommands, 0);
  EXPECT_GE(m.visibleFraction, 0.98); // measured 1.000 uncapped; 0.98 is 6 steps of 300, far above the 0.90 without
  EXPECT_LT(m.finalRangeError, 0.1);  // measured 0.002 m; 0.1 m is the runner's settling tolerance on |r - r*|
}

// The moving S path with a 1-step latency: the compensated controller keeps the target in view for the whole run.
TEST(QuadrotorNMPCController, MovingTargetWithLatency)
{
  const vpFlightMetrics m = fly("moving", 1, 10.0);
  EXPECT_EQ(m.nanCommands, 0);
  EXPECT_GE(m.visibleFraction, 0.99); // measured 1.000; 0.99 is the campaign's success threshold
}

// The gate (a target reversing every 2.4 s), its motion never given to the controller: the estimator's per-stage
// prediction holds the standoff better than the true target velocity given to the task and held constant over the
// horizon (which misses every reversal a horizon ahead).
TEST(QuadrotorNMPCController, EstimatorTracksTheReversingGate)
{
  const vpFlightMetrics est = fly("gate", 0, 12.0), shared = fly("gate", 0, 12.0, true);
  std::printf("gate, 12 s: range_error_mean_m estimated prediction %.3f, true velocity held %.3f; min range %.2f vs "
              "%.2f m\n",
              est.rangeErrorMean, shared.rangeErrorMean, est.minRange, shared.minRange);
  EXPECT_EQ(est.nanCommands, 0);
  EXPECT_LT(est.rangeErrorMean, shared.rangeErrorMean); // measured 0.223 vs 0.914 m
  EXPECT_GE(est.minRange, 1.5);                         // measured 1.58 m: within 0.5 m of r* = 2 m
  EXPECT_GE(est.visibleFraction, 0.98);                 // measured 1.000; 0.98: 5 steps of 240
}

// A gate flight of the Monte-Carlo campaign or of its envelope sweep, its parameters as runs.csv records them (the
// truth vehicle's mass, drag and thrust off the model, the controller not told), flown with \p cfg; the truth
// simulator's minimum range.
struct GateRun
{
  double start[7];  // start offset dx, dy, dz (m), yaw (deg), velocity vx, vy, vz (m/s)
  double target[5]; // x, y, z (m), speed (m/s), amplitude (m)
  double pixelNoise, rangeNoise, dropout;
  unsigned int dropoutBurst, latencySteps, seed;
  double massScale, dragScale, thrustGain;
};
double minRangeOf(const GateRun &g, vpServoNMPCTrackingConfig cfg)
{
  vpQuadrotorScenarioOptions so = vpQuadrotorScenarioOptions::gate();
  vpQuadrotorSimulationOptions &s = so.simulation;
  s.startX += g.start[0];
  s.startY += g.start[1];
  s.startZ += g.start[2];
  s.startYawDeg = g.start[3];
  s.startVx = g.start[4];
  s.startVy = g.start[5];
  s.startVz = g.start[6];
  s.seed = g.seed;
  s.duration = 20.0;
  so.target.x = g.target[0];
  so.target.y = g.target[1];
  so.target.z = g.target[2];
  so.target.speed = g.target[3];
  so.target.amplitude = g.target[4];
  so.target.period = 4.0;
  so.camera.pixelNoise = g.pixelNoise;
  so.camera.rangeNoise = g.rangeNoise;
  so.camera.dropout = g.dropout;
  so.camera.dropoutBurst = g.dropoutBurst;
  so.camera.latencySteps = g.latencySteps;
  vpQuadrotorScenario sc(so);
  vpQuadrotorParameters truth = sc.vehicleParameters();
  truth.mass *= g.massScale;
  truth.dragCoefficients *= g.dragScale;
  truth.thrustGain = g.thrustGain;
  sc.setVehicleParameters(truth);
  cfg.task.maxSolveTime = 1e3; // no wall-time cap: the flight must not depend on the machine load
  vpQuadrotorNMPCController nmpc(sc, vpQuadrotorNMPCController::makeConfig(sc, cfg));
  const vpFlightMetrics m = sc.metrics(sc.run(nmpc));
  EXPECT_EQ(m.nanCommands, 0);
  return m.minRange;
}

// The standoff under uncertainty (vpServoNMPCTrackingConfig::standoffConfidence) on a flight of the Monte-Carlo
// campaign that came within 0.48 m of the target without it (seed 2, run 69: a gate at 2.4 m/s^2 under 9.9 % range
// noise, 24 % dropouts in bursts of 0.5 s, 2 steps of latency): in the approach the estimate had the target 1 m
// further and coming at 0.3 instead of 1.5 m/s. The truth simulator's range is the judge: with the standoff the
// vehicle keeps the safety distance r_min; without it and without the safety-distance penalty it does not.
TEST(QuadrotorNMPCController, StandoffKeepsTheSafetyDistanceWhileTheEstimateIsUncertain)
{
  const GateRun run69{
      {-0.1895831981, 0.05466812844, -0.06753701082, 7.524541592, 0.2686922675, -0.2835713374, 0.1904556501},
      {4.043866183, -0.02639133333, 1.064797177, 1.709173457, 1.239615792},
      0.2179011879,
      0.09908454362,
      0.2387725001,
      10,
      2,
      601487066,
      0.9872732579,
      1.586243031,
      1.051316316};
  vpServoNMPCTrackingConfig without;
  without.standoffConfidence = 0.0;
  without.task.weightSafetyDistance = 0.0;
  const double rMin = vpServoNMPCConfig().distanceMin;
  const double with = minRangeOf(run69, vpServoNMPCTrackingConfig()), none = minRangeOf(run69, without);
  std::printf("campaign seed 2 run 69: min range %.3f m with the standoff, %.3f m without (r_min %.1f m)\n", with, none,
              rMin);
  EXPECT_GE(with, rMin);
  EXPECT_LT(none, rMin); // measured 0.48 m in the campaign
}

// The safety-distance penalty (vpServoNMPCConfig::weightSafetyDistance) on a flight of the envelope sweep beyond what
// the image bound lets the vehicle follow (seed 21, run 261: a gate at 4.0 m/s^2 against the bound's 3.68, exact
// ranges, 2 steps of latency): the estimate is confident, so the standoff stays at r*, and without the penalty the
// plan held the bound's pitch while the target came to 0.31 m. With it the plan gives up the image bound before
// the distance, and the truth simulator's range stays above r_min.
TEST(QuadrotorNMPCController, SafetyDistanceGivesUpTheImageBoundBeforeTheDistance)
{
  const GateRun run261{
      {0.02566190251, 0.1825929707, 0.2029524394, 3.47325912, 0.1969721023, -0.03221429317, 0.2350053882},
      {3.914308149, -0.07054208694, 1.118747439, 2.316016587, 1.340983207},
      0.8002815105,
      0.0,
      0.09297064013,
      4,
      2,
      280918003,
      1.004948852,
      1.852836662,
      1.02539449};
  vpServoNMPCTrackingConfig without;
  without.task.weightSafetyDistance = 0.0;
  const double rMin = vpServoNMPCConfig().distanceMin;
  const double with = minRangeOf(run261, vpServoNMPCTrackingConfig()), none = minRangeOf(run261, without);
  std::printf("envelope seed 21 run 261: min range %.3f m with the safety-distance penalty, %.3f m without (r_min "
              "%.1f m)\n",
              with, none, rMin);
  EXPECT_GE(with, rMin); // measured 1.51 m in the sweep
  EXPECT_LT(none, rMin); // measured 0.31 m in the sweep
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
  EXPECT_FALSE(nmpc.tracking().getEstimator().isInitialised());
  obs.bearing = vpColVector({0.0, 0.0, 1.0});
  nmpc.computeCommand(obs, 0.0);
  EXPECT_TRUE(nmpc.tracking().getEstimator().isInitialised());
}

// A non-finite observation throws and leaves the controller usable: the next valid call returns a finite command.
TEST(QuadrotorNMPCController, BadObservationThrowsAndNextCallWorks)
{
  vpQuadrotorScenarioOptions so = vpQuadrotorScenarioOptions::stationary();
  so.camera.latencySteps = 1;
  const vpQuadrotorScenario sc(so);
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

// The target is lost for good in the middle of the gate flight (every measurement after t = 3 s is missing): after
// the outage timeout the vehicle brakes to rest instead of chasing the estimator's prediction.
TEST(QuadrotorNMPCController, PermanentOutageEndsInASafeHover)
{
  vpQuadrotorScenarioOptions so = vpQuadrotorScenarioOptions::gate();
  so.simulation.duration = 9;
  const vpQuadrotorScenario sc(so);
  const vpCameraSensorModel cam = sc.makeCamera();
  auto source = [&](const vpHomogeneousMatrix &wMb, const vpColVector &pT, double t) {
    vpCameraMeasurement m = cam.project(wMb, pT);
    if (t >= 3.0)
      m.valid = false;
    return m;
  };
  vpServoNMPCTrackingConfig o;
  o.task.maxSolveTime = 1e3; // no wall-time cap: the flight must not depend on the machine load
  vpQuadrotorNMPCController nmpc(sc, vpQuadrotorNMPCController::makeConfig(sc, o));
  const std::vector<vpFlightRecord> log = sc.run(nmpc, source);
  double maxSpeedAfter = 0, speedAtLoss = 0;
  vpColVector pLoss(3, 0.0);
  for (const vpFlightRecord &r : log) {
    const double s = std::sqrt(r.v[0] * r.v[0] + r.v[1] * r.v[1] + r.v[2] * r.v[2]);
    if (std::fabs(r.t - 3.0) < 1e-9) {
      speedAtLoss = s;
      pLoss = vpColVector({r.p[0], r.p[1], r.p[2]});
    }
    if (r.t > 3.0)
      maxSpeedAfter = std::max(maxSpeedAfter, s);
  }
  const vpFlightRecord &last = log.back();
  const double finalSpeed = std::sqrt(last.v[0] * last.v[0] + last.v[1] * last.v[1] + last.v[2] * last.v[2]);
  const double drift = (vpColVector({last.p[0], last.p[1], last.p[2]}) - pLoss).frobeniusNorm();
  std::printf("target lost at t = 3 s at %.2f m/s: max speed after %.2f m/s, final speed %.3f m/s, %.2f m from "
              "where it was lost, final tilt %.2f deg\n",
              speedAtLoss, maxSpeedAfter, finalSpeed, drift,
              vpMath::deg(std::acos(std::cos(last.rpy[0]) * std::cos(last.rpy[1]))));
  // Measured: max speed after 1.08 m/s (at 1.12 m/s when lost), final speed 5e-5 m/s, 0.70 m of drift, level to 1e-5
  // rad. The bounds: 1 s of the plan at the 3 m/s^2 the hover brakes at, then braking; at rest to 0.3 m/s (6 s of
  // hover for a 3 m/s^2 brake from at most 4 m/s); drift under 10 m; level within 5 deg.
  EXPECT_LT(maxSpeedAfter, speedAtLoss + 3.0);
  EXPECT_LT(finalSpeed, 0.3);
  EXPECT_LT(drift, 10.0);
  EXPECT_LT(std::fabs(last.rpy[0]) + std::fabs(last.rpy[1]), vpMath::rad(5.0));
}

// A flight that loses the target while the estimator still trusts its prediction: without the visibility
// constraint the gate flight pitches the target out of the image for seconds at a time, and the estimator's trust
// threshold grows with the predicted range as the vehicle chases the prediction. Measured before the outage timeout
// applied to the estimator path: the vehicle flew off at 35 m/s. Now it never strays far: measured (uncapped) max speed
// 4.32 m/s and max range 4.13 m, with one outage of 23 steps past the 20-step timeout (too short for 1 s of hover: the
// braking itself is PermanentOutageEndsInASafeHover's); bounds 12 m/s (a third of the runaway's speed) and 10 m.
TEST(QuadrotorNMPCController, LostTargetDoesNotRunAway)
{
  vpQuadrotorScenarioOptions so = vpQuadrotorScenarioOptions::gate();
  so.simulation.duration = 12;
  const vpQuadrotorScenario sc(so);
  vpServoNMPCTrackingConfig o;
  o.task.visibility = vpServoNMPCConfig::VISIBILITY_OFF;
  // No wall-time cap: the flight must not depend on the machine load (with the 0.04 s cap it did, run to run).
  o.task.maxSolveTime = 1e3;
  vpQuadrotorNMPCController nmpc(sc, vpQuadrotorNMPCController::makeConfig(sc, o));
  const std::vector<vpFlightRecord> log = sc.run(nmpc);
  const int timeoutSteps = static_cast<int>(std::lround(nmpc.tracking().getTask().getConfig().outageTimeout / sc.dt()));
  double maxSpeed = 0, maxRange = 0;
  int run = 0, longest = 0, longOutages = 0;
  for (size_t i = 0; i < log.size(); ++i) {
    const vpFlightRecord &r = log[i];
    maxSpeed = std::max(maxSpeed, r.speed());
    maxRange = std::max(maxRange, r.trueRange);
    run = r.measValid ? 0 : run + 1;
    longest = std::max(longest, run);
    const bool ends = run > timeoutSteps && (i + 1 == log.size() || log[i + 1].measValid);
    if (ends)
      ++longOutages;
  }
  std::printf("target lost for up to %d steps (timeout %d): %d outages past the timeout; max speed %.2f m/s, max "
              "range %.2f m\n",
              longest, timeoutSteps, longOutages, maxSpeed, maxRange);
  ASSERT_GE(longOutages, 1); // the premise: the target was lost for longer than the timeout
  EXPECT_LT(maxSpeed, 12.0);
  EXPECT_LT(maxRange, 10.0);
}

// The truth vehicle's body-rate loop lags the commanded rates by ~1 / K_p = 0.05 s, which the prediction model does
// not know: riding the TTC constraint while braking, the plan's rates then excite a pitch oscillation. Starting each
// solve from the state predicted that lag ahead removes it (measured on the 15 s approach: total pitch variation of
// the braking 129 -> 30 deg, oscillation 15 -> 0.7 deg, overshoot 0.034 m either way).
TEST(QuadrotorNMPCController, ActuationLagCompensationSmoothsTheTtcBraking)
{
  auto fly = [](std::optional<double> delay) {
    const vpQuadrotorScenario sc("stationary");
    vpServoNMPCTrackingConfig o;
    o.task.maxSolveTime = 1e3;
    vpQuadrotorNMPCController nmpc(sc,
                                   vpQuadrotorNMPCController::makeConfig(sc, o, delay)); // unset: the rate loop's lag
    return sc.metrics(sc.run(nmpc));
  };
  const vpFlightMetrics lag = fly(0.0), comp = fly(std::nullopt);
  std::printf("TTC braking without / with the lag compensation: pitch variation %.1f / %.1f deg, oscillation %.1f / "
              "%.1f deg, overshoot %.3f / %.3f m, in bound %.3f / %.3f\n",
              lag.terminalPitchVariationDeg, comp.terminalPitchVariationDeg, lag.terminalPitchOscillationDeg,
              comp.terminalPitchOscillationDeg, lag.overshoot, comp.overshoot, lag.inBoundFraction,
              comp.inBoundFraction);
  // Measured (uncapped): variation 139 -> 28 deg, oscillation 17.5 -> 0.7 deg, overshoot 0.033 m, visible 1.000.
  // 5 deg splits the oscillations with a margin of 3x either way; 0.05 m of overshoot is 1.5x the measured one.
  EXPECT_LT(comp.terminalPitchVariationDeg, 0.5 * lag.terminalPitchVariationDeg);
  EXPECT_LT(comp.terminalPitchOscillationDeg, 5.0);
  EXPECT_GT(lag.terminalPitchOscillationDeg, 5.0);
  EXPECT_LE(comp.overshoot, 0.05);
  EXPECT_GE(comp.visibleFraction, 1.0);
}
