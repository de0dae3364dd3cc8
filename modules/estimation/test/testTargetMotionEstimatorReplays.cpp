// vpTargetMotionEstimator by exact replays: delayed measurements, outage, gating and track restart, initialisation,
// reset, copy, bad input, dropped measurements, the IMM machinery against equivalent single filters, and no heap
// allocation in propagate() and update().
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/quadrotor/vpCameraSensorModel.h>

#include "targetMotionTestSupport.h"
#include "vpAllocationCounter.h"

TEST(TargetMotionEstimator, DelayedMeasurementEqualsFusingItOnTime)
{
  for (bool imm : {true, false})
    for (unsigned int L : {1u, 3u, 20u}) {
      Script s;
      s.cfg.interactingModels = imm;
      vpTargetMotionEstimator onTime(s.cfg), delayed(s.cfg);
      std::vector<Measurement> z;
      for (int k = 0; k < 60; ++k)
        z.push_back(s.meas(k));
      int k = 0;
      for (; k < 30; ++k) { // same history for both
        s.propagate(onTime, k);
        s.propagate(delayed, k);
        onTime.update(z[k].n, z[k].r);
        delayed.update(z[k].n, z[k].r);
      }
      // Step 30: on time, the measurement is fused at once; delayed, it arrives L steps later.
      s.propagate(onTime, k);
      s.propagate(delayed, k);
      const Status st0 = onTime.update(z[k].n, z[k].r);
      for (unsigned int i = 1; i <= L; ++i) {
        s.propagate(onTime, k + static_cast<int>(i));
        s.propagate(delayed, k + static_cast<int>(i));
      }
      const Status st1 = delayed.update(z[k].n, z[k].r, L);
      EXPECT_EQ(st0, st1);
      EXPECT_NEAR(onTime.getLastNIS(), delayed.getLastNIS(), 1e-9);
      EXPECT_EQ(delayed.getStepsSinceUpdate(), L);
      expectSameEstimate(onTime, delayed, 1e-9);
      // And the two keep agreeing on later measurements.
      for (k = 31 + static_cast<int>(L); k < 60; ++k) {
        s.propagate(onTime, k);
        s.propagate(delayed, k);
        onTime.update(z[k].n, z[k].r);
        delayed.update(z[k].n, z[k].r);
      }
      expectSameEstimate(onTime, delayed, 1e-9);
    }
  // A delayed first measurement initialises at its own time.
  Script s;
  vpTargetMotionEstimator onTime(s.cfg), delayed(s.cfg);
  const Measurement z0 = s.meas(2);
  for (int k = 0; k < 3; ++k) {
    s.propagate(onTime, k);
    s.propagate(delayed, k);
  }
  EXPECT_EQ(onTime.update(z0.n, z0.r), vpTargetMotionEstimator::UPDATE_INITIALISED);
  for (int k = 3; k < 7; ++k) {
    s.propagate(onTime, k);
    s.propagate(delayed, k);
  }
  EXPECT_EQ(delayed.update(z0.n, z0.r, 4), vpTargetMotionEstimator::UPDATE_INITIALISED);
  expectSameEstimate(onTime, delayed, 1e-12);
}

TEST(TargetMotionEstimator, OutageGrowsTheUncertaintyUntilUntrustworthy)
{
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  for (int k = 0; k < 40; ++k) {
    s.propagate(e, k);
    const Measurement z = s.meas(k);
    e.update(z.n, z.r);
  }
  ASSERT_TRUE(e.isTrustworthy());
  EXPECT_EQ(e.getStepsSinceUpdate(), 0u);
  double prev = e.getPositionStd();
  int untrustworthyAt = -1;
  for (int i = 1; i <= 60; ++i) {
    s.propagate(e, 40 + i);
    EXPECT_EQ(e.getStepsSinceUpdate(), static_cast<unsigned int>(i));
    const double sd = e.getPositionStd();
    EXPECT_GT(sd, prev) << "step " << i;
    prev = sd;
    if (untrustworthyAt < 0 && !e.isTrustworthy())
      untrustworthyAt = i;
    const double range = std::sqrt(e.getRelativePosition().sumSquare());
    EXPECT_EQ(e.isTrustworthy(), sd <= std::max(s.cfg.maxPositionStd, s.cfg.maxRelativePositionStd * range));
    EXPECT_TRUE(e.isInitialised());
  }
  std::printf("[outage] position std %.3f m after 3 s without measurement; untrustworthy (> %.1f m) after %d steps\n",
              prev, s.cfg.maxPositionStd, untrustworthyAt);
  EXPECT_GT(untrustworthyAt, 1);
  // A measurement after the outage is accepted and brings the std back down.
  const Measurement z = s.meas(100);
  EXPECT_EQ(e.update(z.n, z.r), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  EXPECT_LT(e.getPositionStd(), 0.5 * prev);
}

TEST(TargetMotionEstimator, OutliersAreGatedThenTheTrackRestarts)
{
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  int k = 0;
  for (; k < 40; ++k) {
    s.propagate(e, k);
    const Measurement z = s.meas(k);
    e.update(z.n, z.r);
  }
  // One 5 m jump: rejected, counted, the state untouched; the next good measurement is accepted.
  s.propagate(e, k);
  const Snapshot before(e);
  const Measurement jump = exact(s.cfg, s.pRel(k) + Vec3(0, 5, 0), s.att(k).R);
  EXPECT_EQ(e.update(jump.n, jump.r), vpTargetMotionEstimator::UPDATE_REJECTED_OUTLIER);
  EXPECT_EQ(e.getOutlierCount(), 1u);
  EXPECT_GT(e.getLastNIS(), s.cfg.gateThreshold);
  EXPECT_EQ(stateOf(e), before.x);
  EXPECT_EQ(eig9(e.getCovariance()), before.P);
  EXPECT_EQ(e.getUpdateCount(), before.updates);
  const Measurement good = s.meas(k);
  EXPECT_EQ(e.update(good.n, good.r), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  // The target jumps for good: maxConsecutiveOutliers rejections, then the next measurement restarts the track.
  const unsigned int updates = e.getUpdateCount();
  for (unsigned int i = 0; i <= s.cfg.maxConsecutiveOutliers; ++i) {
    ++k;
    s.propagate(e, k);
    const Measurement z = exact(s.cfg, s.pRel(k) + Vec3(0, 5, 0), s.att(k).R);
    const Status st = e.update(z.n, z.r);
    if (i < s.cfg.maxConsecutiveOutliers)
      EXPECT_EQ(st, vpTargetMotionEstimator::UPDATE_REJECTED_OUTLIER) << i;
    else
      EXPECT_EQ(st, vpTargetMotionEstimator::UPDATE_REINITIALISED);
  }
  EXPECT_EQ(e.getOutlierCount(), 1u + s.cfg.maxConsecutiveOutliers);
  EXPECT_EQ(e.getUpdateCount(), updates + 1);
  EXPECT_LT((eig(e.getRelativePosition()) - (s.pRel(k) + Vec3(0, 5, 0))).norm(), 1e-9);
  // ... and follows the new position from there.
  ++k;
  s.propagate(e, k);
  const Measurement zj = exact(s.cfg, s.pRel(k) + Vec3(0, 5, 0), s.att(k).R);
  EXPECT_EQ(e.update(zj.n, zj.r), vpTargetMotionEstimator::UPDATE_ACCEPTED);

  // maxConsecutiveOutliers = 0: the first gated measurement restarts the track.
  Script s0;
  s0.cfg.maxConsecutiveOutliers = 0;
  vpTargetMotionEstimator e0(s0.cfg);
  for (k = 0; k < 20; ++k) {
    s0.propagate(e0, k);
    const Measurement m = s0.meas(k);
    e0.update(m.n, m.r);
  }
  s0.propagate(e0, k);
  const Measurement j0 = exact(s0.cfg, s0.pRel(k) + Vec3(0, 5, 0), s0.att(k).R);
  EXPECT_EQ(e0.update(j0.n, j0.r), vpTargetMotionEstimator::UPDATE_REINITIALISED);
  EXPECT_EQ(e0.getOutlierCount(), 0u);
}

TEST(TargetMotionEstimator, InitialisationAndReset)
{
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  EXPECT_FALSE(e.isInitialised());
  EXPECT_FALSE(e.isTrustworthy());
  EXPECT_TRUE(std::isinf(e.getPositionStd()));
  EXPECT_TRUE(std::isinf(e.getVelocityStd()));
  double sigmaP0 = 0.0, sigmaV0 = 0.0;
  e.getLineOfSightStd(sigmaP0, sigmaV0);
  EXPECT_TRUE(std::isinf(sigmaP0));
  EXPECT_TRUE(std::isinf(sigmaV0));
  EXPECT_EQ(stateOf(e), Vec9::Zero());
  EXPECT_EQ(e.getLastNIS(), 0.0);
  EXPECT_EQ(e.predictTargetMotion(5, 0.05).getRows(), 6u);
  const Measurement z = s.meas(0);
  EXPECT_THROW(e.update(z.n, z.r), vpException); // no attitude recorded yet
  s.propagate(e, 0);
  s.propagate(e, 1);
  EXPECT_FALSE(e.isInitialised());
  EXPECT_EQ(e.getStepsSinceUpdate(), 1u);
  const Measurement z1 = s.meas(1);
  EXPECT_EQ(e.update(z1.n, z1.r), vpTargetMotionEstimator::UPDATE_INITIALISED);
  EXPECT_TRUE(e.isInitialised());
  EXPECT_EQ(e.getUpdateCount(), 1u);
  EXPECT_EQ(e.getStepsSinceUpdate(), 0u);
  EXPECT_EQ(e.getLastNIS(), 0.0);
  // p = R_WB (R_BC n r + p_BC) (the body-to-target vector through ViSP's frames), v_T = a_T = 0; covariance blocks
  // R (the measurement's, testTargetBearingRangeMeasurement checks it against the sensor), sigma_v^2 I, sigma_a^2 I.
  const vpHomogeneousMatrix wMc = vpHomogeneousMatrix(vpTranslationVector(0, 0, 0), s.att(1).R) *
                                  vpHomogeneousMatrix(vpTranslationVector(s.cfg.p_BC), s.cfg.R_BC);
  const vpColVector pC({z1.n[0] * z1.r, z1.n[1] * z1.r, z1.n[2] * z1.r, 1.0});
  const vpColVector pW = wMc * pC;
  const Vec3 zW(pW[0], pW[1], pW[2]);
  const Vec9 x = stateOf(e);
  const Mat9 P = eig9(e.getCovariance());
  EXPECT_LT((x.head<3>() - zW).norm(), 1e-12);
  EXPECT_EQ(x.tail<6>(), (Eigen::Matrix<double, 6, 1>::Zero()));
  EXPECT_LT((P.block<3, 3>(3, 3) - 9.0 * Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((P.block<3, 3>(6, 6) - 9.0 * Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(e.getVelocityStd(), 3.0, 1e-9); // initialVelocityStd
  const double cross = P.block<3, 6>(0, 3).cwiseAbs().maxCoeff();
  EXPECT_EQ(cross, 0.0);
  const Mat3 Ppp = P.block<3, 3>(0, 0);
  EXPECT_NEAR(e.getPositionStd(), std::sqrt(Eigen::SelfAdjointEigenSolver<Mat3>(Ppp).eigenvalues()[2]), 1e-9);
  // Along the line of sight u = p / |p|: the velocity prior is isotropic (3 m/s along any direction), the position's
  // is the measurement covariance projected on u.
  double sigmaP = 0.0, sigmaV = 0.0;
  e.getLineOfSightStd(sigmaP, sigmaV);
  const Vec3 u = zW.normalized();
  EXPECT_NEAR(sigmaV, 3.0, 1e-9);
  EXPECT_NEAR(sigmaP, std::sqrt(u.dot(Ppp * u)), 1e-12);
  EXPECT_LE(sigmaP, e.getPositionStd() + 1e-12);
  // A copy evolves like the original.
  vpTargetMotionEstimator copy(e);
  s.propagate(e, 2);
  s.propagate(copy, 2);
  expectSameEstimate(e, copy, 0.0);
  // reset: back to the constructed state, the configuration kept.
  e.reset();
  EXPECT_FALSE(e.isInitialised());
  EXPECT_EQ(e.getUpdateCount(), 0u);
  EXPECT_EQ(e.getOutlierCount(), 0u);
  EXPECT_EQ(e.getStepsSinceUpdate(), 0u);
  EXPECT_EQ(e.getLastNIS(), 0.0);
  EXPECT_THROW(e.update(z1.n, z1.r), vpException);
  EXPECT_EQ(e.getConfig().pixelNoise, s.cfg.pixelNoise);
  s.propagate(e, 3);
  EXPECT_EQ(e.update(z1.n, z1.r), vpTargetMotionEstimator::UPDATE_INITIALISED);
}

TEST(TargetMotionEstimator, BadInputThrowsAndLeavesTheEstimatorUnchanged)
{
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  warmUp(e);
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const vpQuaternionVector qOk = attitude(0.1, 0.0, 0.0).q;
  const vpColVector vOk = col(Vec3(1, 0, 0)), nOk = col(Vec3(0.1, 0.0, 1.0).normalized());
  const std::vector<std::function<void()>> bad = {
      [&] { e.propagate(vpColVector(2, 0.0), qOk); },
      [&] { e.propagate(col(Vec3(nan, 0, 0)), qOk); },
      [&] { e.propagate(col(Vec3(0, inf, 0)), qOk); },
      [&] { e.propagate(vOk, vpQuaternionVector(0, 0, 0, 1.01)); },
      [&] { e.propagate(vOk, vpQuaternionVector(0, 0, 0, 0)); },
      [&] { e.propagate(vOk, vpQuaternionVector(nan, 0, 0, 1)); },
      [&] { e.update(vpColVector(2, 0.0), 5.0); },
      [&] { e.update(col(Vec3(nan, 0, 1)), 5.0); },
      [&] { e.update(col(Vec3(0, 0, 0)), 5.0); },
      [&] { e.update(col(Vec3(0, 0, -1)), 5.0); },
      [&] { e.update(col(Vec3(1, 0, 0)), 5.0); },
      [&] { e.update(nOk, 0.0); },
      [&] { e.update(nOk, -1.0); },
      [&] { e.update(nOk, nan); },
      [&] { e.update(nOk, inf); },
      [&] { e.update(nOk, 2e6); },
      [&] {
        vpTargetMotionEstimatorConfig c = s.cfg;
        c.dt = -1;
        e.setConfig(c);
      },
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const Snapshot before(e);
    EXPECT_THROW(bad[i](), vpException) << "case " << i;
    EXPECT_TRUE(Snapshot(e) == before) << "case " << i;
  }
  EXPECT_EQ(e.getConfig().dt, s.cfg.dt);
  // A quaternion within 1e-3 of unit norm is accepted (and normalised).
  EXPECT_NO_THROW(e.propagate(vOk, vpQuaternionVector(0, 0, 0, 1.0009)));

  // Every configuration field is checked, and the message names it.
  const std::vector<std::pair<const char *, std::function<void(vpTargetMotionEstimatorConfig &)>>> fields = {
      {"dt", [](vpTargetMotionEstimatorConfig &c) { c.dt = 0; }},
      {"dt", [&](vpTargetMotionEstimatorConfig &c) { c.dt = nan; }},
      {"tau", [](vpTargetMotionEstimatorConfig &c) { c.tau = -1; }},
      {"sigmaAcceleration", [](vpTargetMotionEstimatorConfig &c) { c.sigmaAcceleration = -1; }},
      {"sigmaAccelerationQuiet", [](vpTargetMotionEstimatorConfig &c) { c.sigmaAccelerationQuiet = -0.1; }},
      {"sigmaAccelerationQuiet", [&](vpTargetMotionEstimatorConfig &c) { c.sigmaAccelerationQuiet = inf; }},
      {"modeSwitchRate", [](vpTargetMotionEstimatorConfig &c) { c.modeSwitchRate = -1; }},
      {"frequencyWindow", [](vpTargetMotionEstimatorConfig &c) { c.frequencyWindow = 0; }},
      {"frequencyWindow", [](vpTargetMotionEstimatorConfig &c) { c.frequencyWindow = 601; }},
      {"frequencyWindow", [](vpTargetMotionEstimatorConfig &c) { c.dt = 1e-3, c.frequencyWindow = 200; }},
      {"minPeriodicFraction", [](vpTargetMotionEstimatorConfig &c) { c.minPeriodicFraction = 1.5; }},
      {"minPeriodicFraction", [](vpTargetMotionEstimatorConfig &c) { c.minPeriodicFraction = NAN; }},
      {"sigmaJerkPeriodic", [](vpTargetMotionEstimatorConfig &c) { c.sigmaJerkPeriodic = -1; }},
      {"minManoeuvreFrequency", [](vpTargetMotionEstimatorConfig &c) { c.minManoeuvreFrequency = 0; }},
      {"maxManoeuvreFrequency", [](vpTargetMotionEstimatorConfig &c) { c.maxManoeuvreFrequency = 0.2; }},
      {"manoeuvreFrequencies",
       [](vpTargetMotionEstimatorConfig &c) {
         c.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
         c.adaptiveFrequency = true;
         c.manoeuvreFrequencies = {0.0, 1.0};
       }},
      {"sigmaDriftRest", [](vpTargetMotionEstimatorConfig &c) { c.sigmaDriftRest = -0.01; }},
      {"sigmaDriftRest", [&](vpTargetMotionEstimatorConfig &c) { c.sigmaDriftRest = nan; }},
      {"restEntryRate", [](vpTargetMotionEstimatorConfig &c) { c.restEntryRate = -1e-4; }},
      {"restEntryRate", [&](vpTargetMotionEstimatorConfig &c) { c.restEntryRate = inf; }},
      {"modeSwitchRate", [&](vpTargetMotionEstimatorConfig &c) { c.modeSwitchRate = nan; }},
      {"pixelNoise", [](vpTargetMotionEstimatorConfig &c) { c.pixelNoise = 0; }},
      {"rangeNoise", [](vpTargetMotionEstimatorConfig &c) { c.rangeNoise = 0; }},
      {"velocityNoise", [&](vpTargetMotionEstimatorConfig &c) { c.velocityNoise = inf; }},
      {"cam", [](vpTargetMotionEstimatorConfig &c) { c.cam.initPersProjWithoutDistortion(-400, 400, 300, 200); }},
      {"p_BC", [](vpTargetMotionEstimatorConfig &c) { c.p_BC = vpColVector(2, 0.0); }},
      {"p_BC", [&](vpTargetMotionEstimatorConfig &c) { c.p_BC[1] = nan; }},
      {"R_BC", [](vpTargetMotionEstimatorConfig &c) { c.R_BC[0][0] = 2; }},
      {"R_BC",
       [](vpTargetMotionEstimatorConfig &c) {
         for (unsigned int j = 0; j < 3; ++j)
           c.R_BC[0][j] = -c.R_BC[0][j]; // a reflection
       }},
      {"initialVelocityStd", [](vpTargetMotionEstimatorConfig &c) { c.initialVelocityStd = -1; }},
      {"initialAccelerationStd", [&](vpTargetMotionEstimatorConfig &c) { c.initialAccelerationStd = nan; }},
      {"maxLatencySteps", [](vpTargetMotionEstimatorConfig &c) { c.maxLatencySteps = 20000; }},
      {"gateThreshold", [](vpTargetMotionEstimatorConfig &c) { c.gateThreshold = 0; }},
      {"maxPositionStd", [&](vpTargetMotionEstimatorConfig &c) { c.maxPositionStd = nan; }},
      {"maxRelativePositionStd", [&](vpTargetMotionEstimatorConfig &c) { c.maxRelativePositionStd = -0.1; }},
  };
  for (const auto &f : fields) {
    vpTargetMotionEstimatorConfig c;
    EXPECT_NO_THROW(c.validate());
    f.second(c);
    try {
      c.validate();
      ADD_FAILURE() << f.first << " not rejected";
    } catch (const vpException &ex) {
      EXPECT_EQ(ex.getCode(), vpException::badValue);
      EXPECT_NE(std::string(ex.what()).find(f.first), std::string::npos) << ex.what();
    }
    EXPECT_THROW(vpTargetMotionEstimator bad(c), vpException) << f.first;
  }
}

TEST(TargetMotionEstimator, TooOldAndOutOfOrderMeasurementsAreDropped)
{
  Script s;
  s.cfg.maxLatencySteps = 3;
  vpTargetMotionEstimator e(s.cfg);
  s.propagate(e, 0);
  s.propagate(e, 1);
  const Measurement z = s.meas(0);
  Snapshot before(e);
  EXPECT_EQ(e.update(z.n, z.r, 2), vpTargetMotionEstimator::UPDATE_TOO_OLD); // only 2 steps recorded
  EXPECT_TRUE(Snapshot(e) == before);
  for (int k = 2; k < 12; ++k) {
    s.propagate(e, k);
    const Measurement m = s.meas(k);
    e.update(m.n, m.r);
  }
  s.propagate(e, 12);
  before = Snapshot(e);
  EXPECT_EQ(e.update(z.n, z.r, 4), vpTargetMotionEstimator::UPDATE_TOO_OLD); // older than maxLatencySteps
  EXPECT_TRUE(Snapshot(e) == before);
  // Step 11 was fused; a measurement of step 10 now is out of order; two of the same step are both fused.
  EXPECT_EQ(e.update(s.meas(10).n, s.meas(10).r, 2), vpTargetMotionEstimator::UPDATE_TOO_OLD);
  EXPECT_TRUE(Snapshot(e) == before);
  const Measurement m11 = s.meas(11);
  EXPECT_EQ(e.update(m11.n, m11.r, 1), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  EXPECT_EQ(e.update(m11.n, m11.r, 1), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  const Measurement m12 = s.meas(12);
  EXPECT_EQ(e.update(m12.n, m12.r, 0), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  EXPECT_EQ(e.getStepsSinceUpdate(), 0u);
}

TEST(TargetMotionEstimator, LatencyBufferSizeDoesNotChangeOnTimeFusion)
{
  // Measurements fused on time give the same estimate whatever the history kept for delayed ones, down to none
  // (maxLatencySteps = 0): the filter still predicts from the previous step.
  for (bool imm : {true, false}) {
    Script s;
    s.cfg.interactingModels = imm;
    vpTargetMotionEstimatorConfig none = s.cfg;
    none.maxLatencySteps = 0;
    vpTargetMotionEstimator a(none), b(s.cfg);
    for (int k = 0; k < 60; ++k) {
      s.propagate(a, k);
      s.propagate(b, k);
      if (k % 3 != 2) { // an outage step every third step: prediction only
        const Measurement z = s.meas(k);
        EXPECT_EQ(a.update(z.n, z.r), b.update(z.n, z.r)) << k;
      }
      EXPECT_TRUE(a.isInitialised());
      expectSameEstimate(a, b, 0.0);
    }
    EXPECT_EQ(a.update(s.meas(59).n, s.meas(59).r, 1), vpTargetMotionEstimator::UPDATE_TOO_OLD);
    EXPECT_GT(eig(a.getTargetVelocity()).norm(), 0.1); // the target moves: the velocity is estimated
  }
}

TEST(TargetMotionEstimator, PropagateAndUpdateDoNotAllocate)
{
  if (!vpAllocationCounter::available())
    GTEST_SKIP() << "allocation counting needs glibc without AddressSanitizer";
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  warmUp(e);
  std::vector<vpColVector> v, n;
  std::vector<vpQuaternionVector> q;
  std::vector<double> r;
  for (int k = 0; k < 100; ++k) {
    v.push_back(col(s.v(k)));
    q.push_back(s.att(k).q);
    const Measurement z = s.meas(k);
    n.push_back(z.n);
    r.push_back(z.r);
  }
  vpAllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    e.propagate(v[k], q[k]);
    e.update(n[k], r[k], k % 4 == 0 ? 3u : 0u);
  }
  EXPECT_EQ(counter.stop(), 0);
  // The counter is live: a getter that returns a vpColVector allocates.
  vpAllocationCounter getter;
  const vpColVector p = e.getRelativePosition();
  EXPECT_GT(getter.stop(), 0);
  EXPECT_EQ(p.size(), 3u);
}

TEST(TargetMotionEstimator, AdaptiveBankAndRestModelDoNotAllocate)
{
  if (!vpAllocationCounter::available())
    GTEST_SKIP() << "allocation counting needs glibc without AddressSanitizer";
  // The flight adapter's models (quiet, one harmonic model following the frequency, rest) on a fast gate seen from a
  // fixed vehicle: the bank is re-centred (its matrices recomputed) inside the counted steps.
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  cfg.manoeuvreFrequencies = {1.0};
  cfg.adaptiveFrequency = true;
  cfg.restModel = true;
  const vpSimulatedTarget gate = vpSimulatedTarget::gate(vpColVector({4, 0, 1}), 1.0, 2.2, 0.0, 0.0);
  vpCameraSensorModel camera(cfg.cam, 752, 480, cfg.p_BC, 0.0);
  camera.setPixelNoise(0.5);
  camera.setRangeNoise(0.01);
  const Attitude att = attitude(0.0, 0.0, 0.0);
  const vpHomogeneousMatrix wMb(vpTranslationVector(0, 0, 1), att.R);
  std::vector<vpCameraMeasurement> z;
  for (int k = 0; k < 300; ++k)
    z.push_back(camera.measure(wMb, gate.position(k * cfg.dt)));
  const vpColVector v0(3, 0.0);
  vpTargetMotionEstimator e(cfg);
  for (int k = 0; k < 100; ++k) {
    e.propagate(v0, att.q);
    if (z[k].valid)
      e.update(z[k].bearing, z[k].range);
  }
  const double before = e.getManoeuvreFrequency();
  vpAllocationCounter counter;
  for (int k = 100; k < 300; ++k) {
    e.propagate(v0, att.q);
    if (z[k].valid)
      e.update(z[k].bearing, z[k].range);
  }
  EXPECT_EQ(counter.stop(), 0);
  EXPECT_NE(e.getManoeuvreFrequency(), before);
  // reset() puts the bank back where it was configured; a configuration without harmonic models has none.
  e.reset();
  EXPECT_DOUBLE_EQ(e.getManoeuvreFrequency(), 1.0);
  cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_JERK;
  e.setConfig(cfg);
  EXPECT_EQ(e.getManoeuvreFrequency(), 0.0);
}

namespace {
//! Feeds \p a and \p b the same 60 steps of \p s (every third measurement 2 steps late) and checks that they agree on
//! every update's status and NIS.
void replayBoth(Script &s, vpTargetMotionEstimator &a, vpTargetMotionEstimator &b)
{
  for (int k = 0; k < 60; ++k) {
    s.propagate(a, k);
    s.propagate(b, k);
    const Measurement z = s.meas(k);
    EXPECT_EQ(a.update(z.n, z.r, k % 3 == 0 && k > 3 ? 2u : 0u), b.update(z.n, z.r, k % 3 == 0 && k > 3 ? 2u : 0u));
    EXPECT_NEAR(a.getLastNIS(), b.getLastNIS(), 1e-9 * (1.0 + b.getLastNIS()));
  }
}
} // namespace

TEST(TargetMotionEstimator, ImmOfTwoEqualModelsIsTheSingleFilter)
{
  // With sigmaAccelerationQuiet = sigmaAcceleration, mixing, per-model update and combination must give back the
  // single Singer filter (and probabilities that stay at the prior).
  Script s;
  s.cfg.sigmaAccelerationQuiet = s.cfg.sigmaAcceleration;
  vpTargetMotionEstimatorConfig single = s.cfg;
  single.interactingModels = false;
  vpTargetMotionEstimator a(s.cfg), b(single);
  replayBoth(s, a, b);
  expectSameEstimate(a, b, 1e-9, false);
  EXPECT_NEAR(a.getManoeuvreProbability(), 0.5, 1e-12);
  EXPECT_EQ(b.getManoeuvreProbability(), 1.0);
}

TEST(TargetMotionEstimator, BankOfEqualHarmonicModelsIsOneHarmonicModel)
{
  // Without mode switching, an IMM of the quiet model and two equal harmonic models must give back the IMM of the
  // quiet model and one of them (the two copies share its prior probability and evolve alike): checks the update,
  // likelihood normalisation, combination and prediction over more than two models.
  Script s;
  s.cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  s.cfg.modeSwitchRate = 0.0;
  vpTargetMotionEstimatorConfig two = s.cfg, three = s.cfg;
  two.manoeuvreFrequencies = {1.4};
  three.manoeuvreFrequencies = {1.4, 1.4};
  vpTargetMotionEstimator a(three), b(two);
  replayBoth(s, a, b);
  expectSameEstimate(a, b, 1e-9, false);
  EXPECT_NEAR(a.getManoeuvreProbability(), b.getManoeuvreProbability(), 1e-9);
  const vpMatrix Da = a.predictTargetMotion(20, 0.05), Db = b.predictTargetMotion(20, 0.05);
  for (unsigned int k = 0; k <= 20; ++k)
    for (unsigned int i = 0; i < 6; ++i)
      EXPECT_NEAR(Da[k][i], Db[k][i], 1e-9) << k << " " << i;
}

TEST(TargetMotionEstimator, ImmModeProbabilitiesAtInitialisationAndRestart)
{
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  EXPECT_EQ(e.getManoeuvreProbability(), 0.0);
  s.propagate(e, 0);
  const Measurement z = s.meas(0);
  ASSERT_EQ(e.update(z.n, z.r), vpTargetMotionEstimator::UPDATE_INITIALISED);
  EXPECT_EQ(e.getManoeuvreProbability(), 0.5);
  int k = 1;
  for (; k < 40; ++k) {
    s.propagate(e, k);
    const Measurement m = s.meas(k);
    e.update(m.n, m.r);
    EXPECT_GE(e.getManoeuvreProbability(), 0.0);
    EXPECT_LE(e.getManoeuvreProbability(), 1.0);
  }
  EXPECT_NE(e.getManoeuvreProbability(), 0.5);
  // A persistent 5 m jump: rejected maxConsecutiveOutliers times, then the track restarts at the prior 0.5 / 0.5.
  for (unsigned int i = 0; i <= s.cfg.maxConsecutiveOutliers; ++i, ++k) {
    s.propagate(e, k);
    const Measurement j = exact(s.cfg, s.pRel(k) + Vec3(0, 5, 0), s.att(k).R);
    const Status st = e.update(j.n, j.r);
    EXPECT_EQ(st, i < s.cfg.maxConsecutiveOutliers ? vpTargetMotionEstimator::UPDATE_REJECTED_OUTLIER
                                                   : vpTargetMotionEstimator::UPDATE_REINITIALISED);
  }
  EXPECT_EQ(e.getManoeuvreProbability(), 0.5);
  e.reset();
  EXPECT_EQ(e.getManoeuvreProbability(), 0.0);
}
