// vpTargetMotionEstimator's prediction of the target's motion (predictTargetMotion): the Singer mean against the
// continuous model integrated, and the 1 s prediction of the jerk, harmonic and adaptive harmonic models against the
// true motion of reversing (gate) and weaving (S path) targets.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/quadrotor/vpCameraSensorModel.h>

#include "targetMotionTestSupport.h"

namespace {
/*!
  RMS error of the 1 s prediction of the target's displacement against the truth: \p target seen through
  vpCameraSensorModel (0.5 px, 1 % of the range) from a follower 3 m behind, over 20 s, errors from t = 3 s.
*/
double predictionError(const vpTargetMotionEstimatorConfig &cfg, const vpSimulatedTarget &target,
                       double *meanFrequency = nullptr)
{
  vpCameraSensorModel camera(cfg.cam, 752, 480, cfg.p_BC, 0.0);
  camera.setPixelNoise(0.5);
  camera.setRangeNoise(0.01);
  camera.setSeed(5);
  vpTargetMotionEstimator est(cfg);
  const Vec3 dStar(3.0, 0.0, 0.0);
  Vec3 pV = eig(target.position(0.0)) - dStar, vPrev = Vec3::Zero();
  double se = 0.0, sw = 0.0;
  int n = 0, nw = 0;
  const int K = 400, H = 20;
  for (int k = 0; k < K; ++k) {
    const double t = k * cfg.dt;
    if (k > 0) {
      const Vec3 v = 1.5 * (eig(target.position(t - cfg.dt)) - pV - dStar);
      pV += 0.5 * cfg.dt * (vPrev + v);
      vPrev = v;
    }
    const Vec3 pRel = eig(target.position(t)) - pV;
    const Attitude att = attitude(std::atan2(pRel[1], pRel[0]), 0.0, 0.0);
    est.propagate(col(vPrev), att.q);
    const vpCameraMeasurement m = camera.measure(vpHomogeneousMatrix(vpTranslationVector(pV[0], pV[1], pV[2]), att.R),
                                                 col(eig(target.position(t))));
    if (m.valid)
      est.update(m.bearing, m.range);
    if (t >= 3.0 && est.isInitialised()) {
      const vpMatrix D = est.predictTargetMotion(H, cfg.dt);
      const Vec3 dTrue = eig(target.position(t + H * cfg.dt)) - eig(target.position(t));
      se += (Vec3(D[H][0], D[H][1], D[H][2]) - dTrue).squaredNorm();
      ++n;
    }
    if (t >= 15.0) {
      sw += est.getManoeuvreFrequency();
      ++nw;
    }
  }
  if (meanFrequency)
    *meanFrequency = sw / std::max(1, nw);
  return std::sqrt(se / n);
}

//! The gate (1.5 m, 2 m/s: a reversal every 2.4 s, 1.33 rad/s) and the S path (3 m, period 4 s: 1.57 rad/s).
const vpSimulatedTarget kManoeuvringTargets[] = {vpSimulatedTarget::gate(vpColVector({10, 0, 1}), 1.5, 2.0, 0.0, 0.0),
                                                 vpSimulatedTarget::sPath(vpColVector({10, 0, 1}), 3.6, 3.0, 4.0, 0.0)};
const char *kManoeuvringTargetNames[] = {"gate", "S path"};
} // namespace

TEST(TargetMotionEstimator, JerkModelPredictsAReversingTargetBetter)
{
  // Jerk IMM vs the default acceleration IMM.
  for (int ti = 0; ti < 2; ++ti) {
    vpTargetMotionEstimatorConfig acc = singerImmConfig(), jerk = singerImmConfig();
    jerk.motionModel = vpTargetMotionEstimatorConfig::MOTION_SINGER_JERK;
    const double err[2] = {predictionError(acc, kManoeuvringTargets[ti]),
                           predictionError(jerk, kManoeuvringTargets[ti])};
    std::printf("[%s, 0.5 px / 1 %%] RMS error of the 1 s displacement prediction: acceleration IMM %.3f m, jerk IMM "
                "%.3f m\n",
                kManoeuvringTargetNames[ti], err[0], err[1]);
    // Measured: gate 1.21 -> 0.88 m, S path 1.95 -> 1.84 m (its 11.6 m/s^3 of jerk exceeds sigmaJerk).
    EXPECT_LT(err[1], (ti == 0 ? 0.8 : 1.0) * err[0]) << kManoeuvringTargetNames[ti];
  }
}

TEST(TargetMotionEstimator, HarmonicBankPredictsReversingAndWeavingTargetsBest)
{
  // The bank of harmonic models (0.7, 1.4 rad/s: neither at the targets' own frequencies) against the Singer jerk IMM
  // and the acceleration IMM, all with the quiet model of 2 m/s^2 that the flight adapter uses.
  for (int ti = 0; ti < 2; ++ti) {
    vpTargetMotionEstimatorConfig cfg[3] = {singerImmConfig(), singerImmConfig(), singerImmConfig()};
    cfg[1].motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_JERK;
    cfg[2].motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
    double err[3];
    for (int m = 0; m < 3; ++m) {
      cfg[m].sigmaAccelerationQuiet = 2.0;
      err[m] = predictionError(cfg[m], kManoeuvringTargets[ti]);
    }
    std::printf("[%s, 0.5 px / 1 %%, quiet model 2 m/s^2] RMS error of the 1 s displacement prediction: acceleration "
                "IMM %.3f m, jerk IMM %.3f m, harmonic IMM %.3f m\n",
                kManoeuvringTargetNames[ti], err[0], err[1], err[2]);
    // Measured: gate 0.17 m harmonic vs 0.82 m jerk and 0.91 m acceleration; S path 0.69 m vs 1.74 m and 2.03 m.
    // 0.6x is the S path's worst ratio (0.40) with a margin.
    EXPECT_LT(err[2], 0.6 * err[1]) << kManoeuvringTargetNames[ti];
    EXPECT_LT(err[2], 0.6 * err[0]) << kManoeuvringTargetNames[ti];
  }
}

TEST(TargetMotionEstimator, AdaptiveFrequencyFindsTheTargetsFrequency)
{
  // One harmonic model that follows the fitted frequency (from 1 rad/s, with the periodic model) against the fixed
  // bank (0.7, 1.4 rad/s), with the flight adapter's quiet model; gates of 1.2 m at 0.8, 1.33 and 2.2 rad/s (peak speed
  // = omega x amplitude) and the S path (1.57 rad/s laterally, 3.6 m/s forward); 0.5 px / 1 %, 20 s, the frequency
  // averaged over the last 5 s.
  const struct
  {
    const char *name;
    double omega;
    vpSimulatedTarget target;
  } targets[] = {{"gate 0.8 rad/s", 0.8, vpSimulatedTarget::gate(vpColVector({10, 0, 1}), 1.2, 0.96, 0.0, 0.0)},
                 {"gate 1.33 rad/s", 1.33, vpSimulatedTarget::gate(vpColVector({10, 0, 1}), 1.2, 1.6, 0.0, 0.0)},
                 {"gate 2.2 rad/s", 2.2, vpSimulatedTarget::gate(vpColVector({10, 0, 1}), 1.2, 2.64, 0.0, 0.0)},
                 {"S path 1.57 rad/s", 2.0 * M_PI / 4.0, kManoeuvringTargets[1]}};
  for (const auto &tg : targets) {
    vpTargetMotionEstimatorConfig bank = singerImmConfig(), adaptive = singerImmConfig();
    bank.motionModel = adaptive.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
    bank.sigmaAccelerationQuiet = adaptive.sigmaAccelerationQuiet = 2.0;
    adaptive.adaptiveFrequency = true;
    adaptive.manoeuvreFrequencies = {1.0};
    double w = 0.0;
    const double errBank = predictionError(bank, tg.target);
    const double errAdaptive = predictionError(adaptive, tg.target, &w);
    std::printf("[%s, 0.5 px / 1 %%] estimated frequency %.3f rad/s; RMS error of the 1 s displacement prediction: "
                "bank 0.7, 1.4 rad/s %.3f m, adaptive %.3f m\n",
                tg.name, w, errBank, errAdaptive);
    // Measured: within 0.1 % (the targets keep their period exactly; the fit's error is at the Cramer-Rao bound).
    EXPECT_NEAR(w / tg.omega, 1.0, 0.01) << tg.name;
    EXPECT_LT(errAdaptive, errBank) << tg.name;
  }
}

TEST(TargetMotionEstimator, PredictionMatchesTheSingerMeanIntegrated)
{
  for (double tau : {1.0, 0.02, 50.0}) {
    Script s;
    s.cfg.tau = tau;
    vpTargetMotionEstimator e(s.cfg);
    warmUp(e);
    const Vec3 v0 = eig(e.getTargetVelocity()), a0 = eig(e.getTargetAcceleration());
    ASSERT_GT(v0.norm(), 0.1);
    for (double dt : {0.05, 0.13}) {
      const unsigned int N = 30;
      const vpMatrix pred = e.predictTargetMotion(N, dt);
      ASSERT_EQ(pred.getRows(), N + 1);
      ASSERT_EQ(pred.getCols(), 6u);
      // RK4 of d' = v, v' = a, a' = -a / tau, 200 sub-steps per dt.
      Vec3 d = Vec3::Zero(), v = v0, a = a0;
      const int sub = 200;
      const double h = dt / sub;
      for (unsigned int k = 0; k <= N; ++k) {
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(pred[k][i], d[i], 1e-9 * (1.0 + std::fabs(d[i]))) << "tau " << tau << " k " << k;
          EXPECT_NEAR(pred[k][3 + i], v[i], 1e-9 * (1.0 + std::fabs(v[i]))) << "tau " << tau << " k " << k;
        }
        for (int j = 0; j < sub; ++j) {
          auto f = [tau](const Eigen::Matrix<double, 9, 1> &y) {
            Eigen::Matrix<double, 9, 1> dy;
            dy << y.segment<3>(3), y.segment<3>(6), -y.segment<3>(6) / tau;
            return dy;
          };
          Eigen::Matrix<double, 9, 1> y;
          y << d, v, a;
          const auto k1 = f(y), k2 = f(y + h / 2 * k1), k3 = f(y + h / 2 * k2), k4 = f(y + h * k3);
          y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
          d = y.head<3>();
          v = y.segment<3>(3);
          a = y.tail<3>();
        }
      }
    }
    EXPECT_THROW(e.predictTargetMotion(10, 0.0), vpException);
    EXPECT_THROW(e.predictTargetMotion(10, std::nan("")), vpException);
    EXPECT_THROW(e.predictTargetMotion(200000, 0.05), vpException);
  }
}
