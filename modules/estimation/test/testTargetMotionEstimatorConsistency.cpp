// vpTargetMotionEstimator against Monte-Carlo truths of its own models: NEES / NIS consistency of the Singer, jerk
// and harmonic models and of the Singer IMM on a switching truth; the discretisation (transition, input and process
// noise) against the continuous process integrated with fine steps and sampled.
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

// ---------------------------------------------------------------------------------------------------------------

TEST(TargetMotionEstimator, ChiSquareQuantilesMatchTables)
{
  EXPECT_NEAR(normalQuantile(0.975), 1.959964, 1e-6);
  EXPECT_NEAR(normalQuantile(0.999), 3.090232, 1e-6);
  // Tabulated chi-square quantiles; Wilson-Hilferty is within 1 % from 10 dof (the intervals use >= 150 dof).
  const struct
  {
    double p, dof, value;
  } table[] = {{0.025, 10, 3.247},    {0.975, 10, 20.483},   {0.025, 100, 74.222}, {0.975, 100, 129.561},
               {0.025, 500, 439.936}, {0.975, 500, 563.852}, {0.999, 30, 59.703},  {0.5, 50, 49.335}};
  for (const auto &row : table)
    EXPECT_NEAR(chiSquareQuantile(row.p, row.dof), row.value, 0.01 * row.value) << row.p << " " << row.dof;
}

TEST(TargetMotionEstimator, ConsistentOnTheMatchedModel)
{
  const int M = 100, K = 200; // 10 s runs, range sweeping 2 -> 20 -> 2 m
  const struct
  {
    const char *name;
    double sigmaPx, sigmaR;
  } levels[] = {{"worst", 1.7, 0.088}, {"mild", 0.5, 0.01}};
  for (const auto &level : levels) {
    vpTargetMotionEstimatorConfig cfg = singerImmConfig();
    cfg.interactingModels = false; // the single Singer filter on its own model
    cfg.sigmaAcceleration = 3.0;
    cfg.pixelNoise = level.sigmaPx;
    cfg.rangeNoise = level.sigmaR;
    const ConsistencyResult r = runConsistency(cfg, M, K, level.sigmaPx, level.sigmaR, 7u);
    std::printf("[consistency %s: sigma_px %.2f, sigma_r %.3f, M %d runs, K %d steps] NEES (9 dof): mean %.2f, "
                "95%% band [%.2f, %.2f], inside at %.1f %% of the steps; mean %.2f where r < 8 m, %.2f where r > 14 m "
                "| NIS (3 dof): mean %.2f, band [%.2f, %.2f], inside at %.1f %% | gated %d, re-initialised %d of %d "
                "| textbook converted-measurement KF (R at the measured point): NEES mean %.2f, inside at %.1f %%\n",
                level.name, level.sigmaPx, level.sigmaR, M, K, r.neesMean, r.neesLo, r.neesHi,
                100.0 * r.neesFractionInside, r.neesMeanNear, r.neesMeanFar, r.nisMean, r.nisLo, r.nisHi,
                100.0 * r.nisFractionInside, r.rejected, r.reinitialised, M * (K - 1), r.referenceMean,
                100.0 * r.referenceFractionInside);
    // A consistent filter has its NEES / NIS inside the 95 % chi-square band at 95 % of the steps; 90 % allows the
    // sampling error of M runs (measured 0.970 / 0.975 and 0.945 / 0.945 at the two levels).
    EXPECT_GE(r.neesFractionInside, 0.9) << level.name;
    EXPECT_GE(r.nisFractionInside, 0.9) << level.name;
    // The estimator's covariance choices are never worse than the textbook filter on the same data.
    EXPECT_LE(std::fabs(r.neesMean - 9.0), std::fabs(r.referenceMean - 9.0) + 0.1) << level.name;
  }
}

namespace {
//! Prints \p r and checks a single-model filter on its matched model: the per-step NEES and NIS inside their 95 %
//! bands at >= 90 % of the steps (95 % for an exact filter, less the sampling error of M runs; measured 92-96 %), the
//! mean NEES within 0.6 of its 9 degrees of freedom.
void expectConsistentSingleModel(const char *label, int M, int K, const ConsistencyResult &r)
{
  std::printf("[%s, M %d, K %d] NEES (9 dof): mean %.2f, band [%.2f, %.2f], inside at %.1f %% | NIS (3 dof): mean "
              "%.2f, band [%.2f, %.2f], inside at %.1f %% | gated %d\n",
              label, M, K, r.neesMean, r.neesLo, r.neesHi, 100.0 * r.neesFractionInside, r.nisMean, r.nisLo, r.nisHi,
              100.0 * r.nisFractionInside, r.rejected);
  EXPECT_GE(r.neesFractionInside, 0.9);
  EXPECT_GE(r.nisFractionInside, 0.9);
  EXPECT_NEAR(r.neesMean, 9.0, 0.6);
}
} // namespace

TEST(TargetMotionEstimator, JerkModelConsistentOnItsMatchedModel)
{
  // The Singer jerk model on a Monte-Carlo of its own continuous process (Euler-Maruyama): NEES of [p, v_T, a_T]
  // (the jerk is not observable through getCovariance(); a consistent 12-state filter has a consistent marginal).
  const int M = 100, K = 200;
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  cfg.interactingModels = false;
  cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_SINGER_JERK;
  cfg.sigmaJerk = 5.0;
  cfg.pixelNoise = 1.0;
  cfg.rangeNoise = 0.03;
  JerkTruth truth(cfg.tau, cfg.sigmaJerk, cfg.dt);
  const ConsistencyResult r = runConsistency(cfg, M, K, cfg.pixelNoise, cfg.rangeNoise, 11u, false, &truth);
  expectConsistentSingleModel("jerk model consistency: 1 px, 3 %", M, K, r);
}

TEST(TargetMotionEstimator, HarmonicModelConsistentOnItsMatchedModel)
{
  // One harmonic-acceleration model (a'' = -omega^2 a + w) on a Monte-Carlo of its own continuous process
  // (Euler-Maruyama, 200 sub-steps): NEES of [p, v_T, a_T] and NIS inside their 95 % bands.
  const int M = 100, K = 200;
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  cfg.interactingModels = false;
  cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  cfg.manoeuvreFrequencies = {1.5};
  cfg.sigmaJerkHarmonic = 3.0;
  cfg.pixelNoise = 1.0;
  cfg.rangeNoise = 0.03;
  JerkTruth truth(cfg.tau, cfg.sigmaJerkHarmonic, cfg.dt);
  truth.omega = cfg.manoeuvreFrequencies[0];
  const ConsistencyResult r = runConsistency(cfg, M, K, cfg.pixelNoise, cfg.rangeNoise, 13u, false, &truth);
  expectConsistentSingleModel("harmonic model consistency: omega 1.5 rad/s, 1 px, 3 %", M, K, r);
}

TEST(TargetMotionEstimator, ImmIsApproximatelyConsistentOnASwitchingTruth)
{
  // The truth switches between the two Singer models as the assumed Markov chain (0.5/s, sigma_a 0.3 and 6 m/s^2),
  // the range sweeping 2 -> 20 -> 2 m as in ConsistentOnTheMatchedModel; worst noise.
  const int M = 100, K = 200;
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  cfg.pixelNoise = 1.7;
  cfg.rangeNoise = 0.088;
  const ConsistencyResult r = runConsistency(cfg, M, K, 1.7, 0.088, 17u, true);
  std::printf("[IMM consistency, switching truth, 1.7 px / 8.8 %%, M %d, K %d] NEES (9 dof): mean %.2f (exact-filter "
              "95%% band [%.2f, %.2f], inside at %.1f %% of the steps) | NIS (3 dof): mean %.2f, inside [%.2f, %.2f] "
              "at %.1f %% | truth manoeuvring %.1f %% of the time; manoeuvre probability %.2f in the quiet mode, %.2f "
              "in the manoeuvring one | gated %d, re-initialised %d\n",
              M, K, r.neesMean, r.neesLo, r.neesHi, 100.0 * r.neesFractionInside, r.nisMean, r.nisLo, r.nisHi,
              100.0 * r.nisFractionInside, 100.0 * r.modeFraction, r.manoeuvreProbability[0], r.manoeuvreProbability[1],
              r.rejected, r.reinitialised);
  // An IMM is only approximately consistent (its mixture is not Gaussian): measured NEES mean 9.70 (9 dof) and NIS
  // mean 3.09 (3 dof), asserted within -15 % / +20 % of the degrees of freedom; manoeuvre probability 0.29 vs 0.66.
  EXPECT_GT(r.neesMean, 0.85 * 9.0);
  EXPECT_LT(r.neesMean, 1.2 * 9.0);
  EXPECT_GT(r.nisMean, 0.85 * 3.0);
  EXPECT_LT(r.nisMean, 1.2 * 3.0);
  EXPECT_LT(r.manoeuvreProbability[0], r.manoeuvreProbability[1]);
}

namespace {
//! Integrates dx/dt = A x - [v_W(t); 0; 0] and dP/dt = A P + P A^T + G q G^T (per axis, A the Singer matrix) over T
//! with RK4 and n steps, v_W linear between v0 and v1.
void integrateSinger(double tau, double sigma, double T, const Vec3 &v0, const Vec3 &v1, int n, Vec9 &x, Mat9 &P)
{
  Mat9 A = Mat9::Zero();
  A.block<3, 3>(0, 3).setIdentity();
  A.block<3, 3>(3, 6).setIdentity();
  A.block<3, 3>(6, 6) = -Mat3::Identity() / tau;
  Mat9 Qc = Mat9::Zero();
  Qc.block<3, 3>(6, 6) = 2.0 * sigma * sigma / tau * Mat3::Identity();
  auto fx = [&](double t, const Vec9 &s) {
    Vec9 d = A * s;
    d.head<3>() -= v0 + (v1 - v0) * (t / T);
    return d;
  };
  auto fP = [&](const Mat9 &S) -> Mat9 { return A * S + S * A.transpose() + Qc; };
  const double h = T / n;
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    const Vec9 k1 = fx(t, x), k2 = fx(t + h / 2, x + h / 2 * k1), k3 = fx(t + h / 2, x + h / 2 * k2),
               k4 = fx(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const Mat9 l1 = fP(P), l2 = fP(P + h / 2 * l1), l3 = fP(P + h / 2 * l2), l4 = fP(P + h * l3);
    P += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
  }
}
} // namespace

TEST(TargetMotionEstimator, PropagationEqualsTheContinuousModelIntegrated)
{
  // Transition, input and process noise against RK4 on the mean and the covariance (Lyapunov) ODE; tau from much
  // shorter than dt (alpha dt = 5) to nearly constant acceleration.
  const struct
  {
    double tau, sigma, dt;
  } cases[] = {{1.0, 3.0, 0.05}, {0.01, 3.0, 0.05}, {1000.0, 0.5, 0.05}, {2.0, 1.0, 0.5}};
  for (const auto &c : cases) {
    vpTargetMotionEstimatorConfig cfg = singerImmConfig();
    cfg.interactingModels = false; // one Singer model (the IMM's models are each this, see the IMM tests)
    cfg.tau = c.tau;
    cfg.sigmaAcceleration = c.sigma;
    cfg.dt = c.dt;
    cfg.velocityNoise = 0.0;
    cfg.gateThreshold = std::numeric_limits<double>::infinity();
    vpTargetMotionEstimator est(cfg);
    warmUp(est);
    Vec9 x = stateOf(est);
    Mat9 P = eig9(est.getCovariance());
    const Vec3 v0 = Vec3(0.2, 0.1 * 29 * cfg.dt, 0.0), v1(-1.0, 2.0, 0.5);
    est.propagate(col(v1), attitude(0, 0, 0).q);
    integrateSinger(c.tau, c.sigma, c.dt, v0, v1, 4000, x, P);
    const Vec9 xe = stateOf(est);
    const Mat9 Pe = eig9(est.getCovariance());
    for (int i = 0; i < 9; ++i) {
      EXPECT_NEAR(xe[i], x[i], 1e-9 * (1.0 + std::fabs(x[i]))) << "tau " << c.tau << " x" << i;
      for (int j = 0; j < 9; ++j)
        EXPECT_NEAR(Pe(i, j), P(i, j), 1e-9 * std::sqrt(P(i, i) * P(j, j))) << "tau " << c.tau << " P" << i << j;
    }
  }
  // The input noise adds velocityNoise^2 dt^2 to the position block only.
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  cfg.interactingModels = false;
  cfg.velocityNoise = 0.0;
  vpTargetMotionEstimator a(cfg);
  cfg.velocityNoise = 0.4;
  vpTargetMotionEstimator b(cfg);
  warmUp(a, 1);
  warmUp(b, 1);
  a.propagate(col(Vec3(1, 2, 3)), attitude(0, 0, 0).q);
  b.propagate(col(Vec3(1, 2, 3)), attitude(0, 0, 0).q);
  const Mat9 D = eig9(b.getCovariance()) - eig9(a.getCovariance());
  Mat9 expected = Mat9::Zero();
  expected.block<3, 3>(0, 0) = 0.4 * 0.4 * cfg.dt * cfg.dt * Mat3::Identity();
  EXPECT_LT((D - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(TargetMotionEstimator, ProcessNoiseMatchesMonteCarloOfTheContinuousProcess)
{
  // Start from a (numerically) known state: tiny measurement noise and zero prior stds, so that the covariance
  // after one propagate() is Q. The truth: Euler-Maruyama of the continuous Singer SDE with 500 sub-steps.
  for (double tau : {1.0, 0.02}) {
    vpTargetMotionEstimatorConfig cfg = singerImmConfig();
    cfg.interactingModels = false;
    cfg.tau = tau;
    cfg.pixelNoise = 1e-6;
    cfg.rangeNoise = 1e-9;
    cfg.velocityNoise = 0.0;
    cfg.initialVelocityStd = 0.0;
    cfg.initialAccelerationStd = 0.0;
    vpTargetMotionEstimator est(cfg);
    const Attitude att = attitude(0, 0, 0);
    est.propagate(col(Vec3::Zero()), att.q);
    ASSERT_EQ(est.update(col(Vec3(0, 0, 1)), 5.0), vpTargetMotionEstimator::UPDATE_INITIALISED);
    est.propagate(col(Vec3::Zero()), att.q);
    const Mat9 Q = eig9(est.getCovariance());
    const Vec9 x0 = Vec9::Zero(); // the covariance does not depend on the mean
    const int runs = 10000, sub = 500;
    const double h = cfg.dt / sub, q = 2.0 * cfg.sigmaAcceleration * cfg.sigmaAcceleration / tau;
    std::mt19937_64 rng(11);
    std::normal_distribution<double> N(0.0, 1.0);
    Mat9 S = Mat9::Zero();
    for (int m = 0; m < runs; ++m) {
      Vec9 x = x0;
      for (int i = 0; i < sub; ++i) {
        const Vec9 xp = x;
        for (int ax = 0; ax < 3; ++ax) {
          x[ax] += h * xp[3 + ax];
          x[3 + ax] += h * xp[6 + ax];
          x[6 + ax] += -h * xp[6 + ax] / tau + std::sqrt(q * h) * N(rng);
        }
      }
      S += x * x.transpose() / runs;
    }
    // Sample-covariance standard error sqrt((Q_ii Q_jj + Q_ij^2) / runs); 5 of them.
    int checked = 0;
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j) {
        const double se = std::sqrt((Q(i, i) * Q(j, j) + Q(i, j) * Q(i, j)) / runs);
        EXPECT_NEAR(S(i, j), Q(i, j), 5.0 * se) << "tau " << tau << " Q" << i << j;
        ++checked;
      }
    std::printf("[process noise, tau %.2f] Q_pp %.4e (MC %.4e), Q_pv %.4e (MC %.4e), Q_vv %.4e (MC %.4e), Q_aa "
                "%.4e (MC %.4e), %d elements within 5 standard errors\n",
                tau, Q(0, 0), S(0, 0), Q(0, 3), S(0, 3), Q(3, 3), S(3, 3), Q(6, 6), S(6, 6), checked);
  }
}
