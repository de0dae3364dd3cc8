/*
 * vpServoNMPCTracking: the coupling of the target-motion estimator and the task, checked on its outcomes (statuses,
 * counts of time, the plan's target motion) against what the class promises, and its bad-input behaviour.
 */
#include <visp3/nmpc/vpServoNMPCTracking.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {
const vpQuaternionVector kLevel(0, 0, 0, 1);
const vpColVector kRest(3, 0.0);

// A target at rest 5 m straight ahead of the level camera (camera z axis = body x axis).
vpColVector ahead()
{
  return vpColVector({0.0, 0.0, 1.0});
}

vpServoNMPCTrackingConfig testConfig()
{
  vpServoNMPCTrackingConfig cfg;
  cfg.task.maxSolveTime = 1.0; // the iteration cap alone: no dependence on the machine load
  return cfg;
}
} // namespace

TEST(ServoNMPCTracking, DefaultsAreTheTaskAndEstimatorDefaults)
{
  const vpServoNMPCTrackingConfig cfg;
  EXPECT_NO_THROW(cfg.validate());
  EXPECT_EQ(cfg.task.solver, vpServoNMPCConfig().solver);
  EXPECT_EQ(cfg.estimator.motionModel, vpTargetMotionEstimatorConfig().motionModel);
  // The estimator always sees the task's camera and step.
  vpServoNMPCTrackingConfig c = testConfig();
  c.task.dt = 0.04;
  c.estimator.dt = 0.5;
  const vpServoNMPCTracking t(c);
  EXPECT_EQ(t.getEstimator().getConfig().dt, 0.04);
  EXPECT_EQ(t.getEstimator().getConfig().cam.get_px(), c.task.cam.get_px());
  // estimatorConfig(): the estimator's own settings with the task's step, intrinsics and extrinsics, the values set
  // here.
  c.task.cam = vpCameraParameters(300.0, 310.0, 320.0, 200.0);
  c.task.p_BC = vpColVector({0.15, -0.02, 0.03});
  c.task.R_BC = vpRotationMatrix({0, 0, 1, 1, 0, 0, 0, 1, 0});
  c.estimator.pixelNoise = 0.7;
  const vpTargetMotionEstimatorConfig e = c.estimatorConfig();
  EXPECT_EQ(e.dt, 0.04);
  EXPECT_EQ(e.cam.get_px(), 300.0);
  EXPECT_EQ(e.cam.get_py(), 310.0);
  EXPECT_EQ(e.cam.get_u0(), 320.0);
  EXPECT_EQ(e.cam.get_v0(), 200.0);
  EXPECT_EQ(e.p_BC[0], 0.15);
  EXPECT_EQ(e.p_BC[1], -0.02);
  EXPECT_EQ(e.p_BC[2], 0.03);
  EXPECT_EQ(e.R_BC[1][0], 1.0);
  EXPECT_EQ(e.R_BC[0][2], 1.0);
  EXPECT_EQ(e.pixelNoise, 0.7);
}

TEST(ServoNMPCTracking, OutageIsCountedFromTheLastDetectionThenHovers)
{
  vpServoNMPCTracking t(testConfig());
  EXPECT_EQ(t.getLastSolveSummary().status, vpServoNMPCSummary::STATUS_NONE);
  t.computeControlLawWithoutMeasurement(kRest, kLevel); // before any detection: hover
  EXPECT_EQ(t.getLastSolveSummary().status, vpServoNMPCSummary::STATUS_HOVER);
  EXPECT_FALSE(t.lastSolveOk());
  for (int k = 0; k < 20; ++k)
    t.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel);
  EXPECT_TRUE(t.lastSolveOk());
  const double dt = t.getConfig().task.dt, timeout = t.getConfig().task.outageTimeout;
  const int within = static_cast<int>(std::floor(timeout / dt + 1e-9));
  for (int k = 1; k <= within; ++k) {
    const vpColVector u = t.computeControlLawWithoutMeasurement(kRest, kLevel);
    ASSERT_EQ(u.size(), 4u);
    EXPECT_EQ(t.getLastSolveSummary().status, vpServoNMPCSummary::STATUS_OUTAGE_PROPAGATED) << "frame " << k;
    EXPECT_NEAR(t.getLastSolveSummary().outageDuration, k * dt, 1e-9);
    EXPECT_FALSE(t.lastSolveOk()); // no detection this frame
  }
  t.computeControlLawWithoutMeasurement(kRest, kLevel); // one period past the timeout
  EXPECT_EQ(t.getLastSolveSummary().status, vpServoNMPCSummary::STATUS_HOVER);
  // A detection ends the outage.
  t.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel);
  EXPECT_NE(t.getLastSolveSummary().status, vpServoNMPCSummary::STATUS_HOVER);
  EXPECT_EQ(t.getLastSolveSummary().outageDuration, 0.0);
  EXPECT_TRUE(t.lastSolveOk());
}

TEST(ServoNMPCTracking, PredictionIsUsedOnceTheVelocityIsKnownWellEnough)
{
  vpServoNMPCTrackingConfig cfg = testConfig();
  vpServoNMPCTracking t(cfg);
  t.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel);
  // The first detection: the velocity is known only to its prior, above the gate.
  ASSERT_GT(t.getEstimator().getVelocityStd(), cfg.maxPredictionVelocityStd);
  EXPECT_FALSE(t.isPredictionUsed());
  int frames = 1;
  while (!t.isPredictionUsed() && frames < 200) {
    t.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel);
    ++frames;
  }
  ASSERT_TRUE(t.isPredictionUsed());
  EXPECT_LE(t.getEstimator().getVelocityStd(), cfg.maxPredictionVelocityStd);
  // A known target velocity replaces the prediction: the plan's target moves with it.
  t.setTargetVelocity(vpColVector({1.0, 0.0, 0.0}));
  t.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel);
  EXPECT_FALSE(t.isPredictionUsed());
  EXPECT_NEAR(t.getTask().getSolver().getTargetDisplacement()[0], 1.0 * cfg.task.dt, 1e-12);
  t.resetTargetVelocity();
  t.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel);
  EXPECT_TRUE(t.isPredictionUsed());
}

TEST(ServoNMPCTracking, BadInputThrowsAndChangesNothing)
{
  vpServoNMPCTracking t(testConfig());
  t.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel);
  const unsigned int updates = t.getEstimator().getUpdateCount();
  const vpColVector p = t.getEstimator().getRelativePosition();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(t.computeControlLawFromBearing(vpColVector({0.0, 0.0, -1.0}), 5.0, kRest, kLevel), vpException);
  EXPECT_THROW(t.computeControlLawFromBearing(ahead(), -1.0, kRest, kLevel), vpException);
  EXPECT_THROW(t.computeControlLawFromBearing(ahead(), nan, kRest, kLevel), vpException);
  EXPECT_THROW(t.computeControlLawFromBearing(ahead(), 5.0, vpColVector({nan, 0.0, 0.0}), kLevel), vpException);
  EXPECT_THROW(t.computeControlLawWithoutMeasurement(kRest, vpQuaternionVector(0, 0, 0, 2)), vpException);
  EXPECT_THROW(t.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel, 1000), vpException); // latency too old
  EXPECT_THROW(t.setTargetVelocity(vpColVector({nan, 0.0, 0.0})), vpException);
  EXPECT_EQ(t.getEstimator().getUpdateCount(), updates);
  EXPECT_EQ((t.getEstimator().getRelativePosition() - p).frobeniusNorm(), 0.0);
  for (double k : {-1.0, nan, std::numeric_limits<double>::infinity()}) {
    vpServoNMPCTrackingConfig c = testConfig();
    c.standoffConfidence = k;
    EXPECT_THROW(c.validate(), vpException) << k;
    c = testConfig();
    c.standoffLookahead = k;
    EXPECT_THROW(c.validate(), vpException) << k;
  }
  vpServoNMPCTrackingConfig bad = testConfig();
  bad.maxPredictionVelocityStd = 0.0;
  EXPECT_THROW(t.setConfig(bad), vpException);
  EXPECT_THROW(vpServoNMPCTracking{bad}, vpException);
  bad = testConfig();
  bad.estimator.tau = -1.0;
  EXPECT_THROW(bad.validate(), vpException);
}

// The standoff: p* lengthened along itself by the estimate's line-of-sight uncertainty while it is large, back to
// p* once the (stationary) target is known; with standoffConfidence = 0 always p*.
TEST(ServoNMPCTracking, StandoffCoversTheEstimatesUncertaintyThenReturnsToTheDesiredRange)
{
  const vpServoNMPCTrackingConfig cfg = testConfig();
  const vpColVector p_star = cfg.task.desiredRelativePosition;
  const double r_star = p_star.frobeniusNorm();
  vpServoNMPCTracking t(cfg);
  EXPECT_EQ(t.getStandoff(), r_star); // before any plan
  t.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel);
  double sp = 0.0, sv = 0.0;
  t.getEstimator().getLineOfSightStd(sp, sv);
  ASSERT_NEAR(sv, 3.0, 1e-9); // the velocity prior: the first plan stays back
  const double expected = cfg.task.distanceMin + cfg.standoffConfidence * (sp + cfg.standoffLookahead * sv);
  ASSERT_GT(expected, r_star);
  EXPECT_NEAR(t.getStandoff(), expected, 1e-12);
  // The task plans towards p* scaled along itself: same direction, the standoff's length.
  const vpColVector p_task = t.getTask().getConfig().desiredRelativePosition;
  EXPECT_NEAR(p_task.frobeniusNorm(), expected, 1e-12);
  EXPECT_NEAR((p_task / expected - p_star / r_star).frobeniusNorm(), 0.0, 1e-12);
  // The stationary target seen for 10 s: its velocity is known, the standoff is p* again.
  for (int k = 0; k < 200; ++k)
    t.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel);
  t.getEstimator().getLineOfSightStd(sp, sv);
  EXPECT_LT(cfg.task.distanceMin + cfg.standoffConfidence * (sp + cfg.standoffLookahead * sv), r_star);
  EXPECT_EQ(t.getStandoff(), r_star);
  EXPECT_EQ((t.getTask().getConfig().desiredRelativePosition - p_star).frobeniusNorm(), 0.0);
  // Off: the first plan already flies to p*.
  vpServoNMPCTrackingConfig off = testConfig();
  off.standoffConfidence = 0.0;
  vpServoNMPCTracking t0(off);
  t0.computeControlLawFromBearing(ahead(), 5.0, kRest, kLevel);
  EXPECT_EQ(t0.getStandoff(), r_star);
  EXPECT_EQ((t0.getTask().getConfig().desiredRelativePosition - p_star).frobeniusNorm(), 0.0);
  // A new configuration gives the task the configured p* back.
  t.setConfig(cfg);
  EXPECT_EQ(t.getStandoff(), r_star);
}

// A far target (5e5 m) seen first, with its 3 m/s velocity prior, and a large margin: the standoff is capped, the
// plan is made, no exception (the task refuses a p* beyond 1e6 m).
TEST(ServoNMPCTracking, StandoffStaysWithinTheTasksBoundOnTheReference)
{
  vpServoNMPCTrackingConfig cfg = testConfig();
  cfg.standoffConfidence = 100.0;
  cfg.standoffLookahead = 100.0;
  vpServoNMPCTracking t(cfg);
  vpColVector u;
  ASSERT_NO_THROW(u = t.computeControlLawFromBearing(ahead(), 5.0e5, kRest, kLevel));
  double sp = 0.0, sv = 0.0;
  t.getEstimator().getLineOfSightStd(sp, sv);
  ASSERT_GT(cfg.task.distanceMin + cfg.standoffConfidence * (sp + cfg.standoffLookahead * sv), 1.0e6);
  EXPECT_EQ(t.getStandoff(), vpServoNMPCTrackingConfig::kMaxStandoff);
  ASSERT_EQ(u.size(), 4u);
  for (unsigned int i = 0; i < 4; ++i)
    EXPECT_TRUE(std::isfinite(u[i]));
}
