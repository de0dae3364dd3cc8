// The Interacting Multiple Model part of vpTargetMotionEstimator (vpTargetInteractingModels.h): the Markov table
// (stochastic, exponential dwell times), the mixing and prediction against the moments of the whole mixture (models
// sharing one transition), the combination against samples of the mixture, and the mode probabilities against
// Bayes' rule with the Gaussian densities.
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "vpTargetInteractingModels.h"

using namespace vpTargetEstimation;

namespace {
using Config = vpTargetMotionEstimatorConfig;

//! A random covariance (A A^T + 0.1 I) of the [p, v, a] block, the jerk block zero.
Mat12 randomCovariance(std::mt19937_64 &rng)
{
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Matrix<double, 9, 9> A;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j)
      A(i, j) = N(rng);
  Mat12 P = Mat12::Zero();
  P.topLeftCorner<9, 9>() = A * A.transpose() + 0.1 * Eigen::Matrix<double, 9, 9>::Identity();
  return P;
}

//! A step with \p n models of random means (jerk zero), covariances and probabilities.
StepRecord randomStep(int n, std::mt19937_64 &rng)
{
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.1, 1.0);
  StepRecord e;
  double s = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 9; ++i)
      e.xm[j][i] = 2.0 * N(rng);
    e.Pm[j] = randomCovariance(rng);
    e.mu[j] = U(rng);
    s += e.mu[j];
  }
  for (int j = 0; j < n; ++j)
    e.mu[j] /= s;
  e.hasState = true;
  return e;
}

Config singerImm()
{
  Config cfg;
  cfg.motionModel = Config::MOTION_SINGER_ACCELERATION;
  cfg.sigmaAccelerationQuiet = 0.3;
  cfg.restModel = false;
  return cfg;
}
} // namespace

TEST(TargetInteractingModels, MarkovTableIsStochasticWithExponentialDwellTimes)
{
  Config cfg; // quiet, harmonic, rest
  cfg.modeSwitchRate = 0.5;
  cfg.restEntryRate = 0.2;
  for (bool rest : {true, false}) {
    cfg.restModel = rest;
    cfg.manoeuvreFrequencies = {1.0};
    ModelBank bank;
    bank.configure(cfg);
    InteractingModels imm;
    imm.configure(cfg, bank);
    for (int i = 0; i < bank.size(); ++i) {
      double row = 0.0;
      for (int j = 0; j < bank.size(); ++j) {
        EXPECT_GE(imm.transitionProbability(i, j), 0.0);
        row += imm.transitionProbability(i, j);
      }
      EXPECT_NEAR(row, 1.0, 1e-15) << i;
    }
    // The probability of staying 1 s in the quiet model is exp(-(modeSwitchRate + restEntryRate) 1 s): the time to
    // the next switch is exponential with the sum of the rates out of it; exactly with one rate, to first order in
    // dt with two (1 - p - q differs from e^{-(lambda + rho) dt} by lambda rho dt^2 per step: 0.5 % over 1 s here).
    const int steps = static_cast<int>(std::lround(1.0 / cfg.dt));
    const double rateOut = cfg.modeSwitchRate + (rest ? cfg.restEntryRate : 0.0);
    EXPECT_NEAR(std::pow(imm.transitionProbability(0, 0), steps), std::exp(-rateOut),
                (rest ? 1e-2 : 1e-12) * std::exp(-rateOut));
    if (rest) { // the rest model is left at modeSwitchRate, shared by the other models
      const int r = bank.restIndex();
      EXPECT_NEAR(std::pow(imm.transitionProbability(r, r), steps), std::exp(-cfg.modeSwitchRate), 1e-12);
      EXPECT_DOUBLE_EQ(imm.transitionProbability(r, 0), imm.transitionProbability(r, 1));
    }
  }
}

TEST(TargetInteractingModels, PredictionKeepsTheMomentsOfTheMixture)
{
  // The two Singer models share the transition (it does not depend on sigma): the IMM's mixing then moves no
  // probability mass, only redistributes it, so the combined prediction is the prediction of the whole mixture,
  // x+ = Phi x - u and P+ = Phi P Phi^T + sum_j c_j Q_j, c the predicted mode probabilities.
  std::mt19937_64 rng(3);
  Config cfg = singerImm();
  cfg.modeSwitchRate = 4.0; // a lot of mixing
  ModelBank bank;
  bank.configure(cfg);
  InteractingModels imm;
  imm.configure(cfg, bank);
  ASSERT_EQ((bank.transition(0) - bank.transition(1)).cwiseAbs().maxCoeff(), 0.0);
  for (int trial = 0; trial < 5; ++trial) {
    StepRecord from = randomStep(2, rng), to;
    InteractingModels::combine(2, from);
    const Vec3 u(0.1, -0.2, 0.05);
    imm.predict(bank, from, u, to);
    // Chapman-Kolmogorov: c_j = sum_i Pi_ij mu_i.
    double c[2];
    for (int j = 0; j < 2; ++j) {
      c[j] = imm.transitionProbability(0, j) * from.mu[0] + imm.transitionProbability(1, j) * from.mu[1];
      EXPECT_NEAR(to.mu[j], c[j], 1e-15);
    }
    const Mat12 &Phi = bank.transition(0);
    Vec12 x = Phi * from.x;
    x.head<3>() -= u;
    const Mat12 P = Phi * from.P * Phi.transpose() + c[0] * bank.processNoise(0) + c[1] * bank.processNoise(1);
    EXPECT_LT((to.x - x).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + x.cwiseAbs().maxCoeff()));
    EXPECT_LT((to.P - P).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + P.cwiseAbs().maxCoeff()));
    EXPECT_TRUE(to.hasState);
  }
  // Without switching, each model is predicted on its own: x_j+ = Phi x_j - u, P_j+ = Phi P_j Phi^T + Q_j.
  cfg.modeSwitchRate = 0.0;
  imm.configure(cfg, bank);
  StepRecord from = randomStep(2, rng), to;
  imm.predict(bank, from, Vec3::Zero(), to);
  for (int j = 0; j < 2; ++j) {
    const Mat12 &Phi = bank.transition(j);
    const Mat12 P = Phi * from.Pm[j] * Phi.transpose() + bank.processNoise(j);
    EXPECT_LT((to.xm[j] - Phi * from.xm[j]).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((to.Pm[j] - P).cwiseAbs().maxCoeff(), 1e-12 * P.cwiseAbs().maxCoeff());
    EXPECT_NEAR(to.mu[j], from.mu[j], 1e-15); // c / sum(c), the sum 1 to rounding
  }
}

TEST(TargetInteractingModels, CombinationIsTheMomentsOfTheMixtureSamples)
{
  // 400000 samples of the mixture sum_j mu_j N(x_j, P_j): the combined mean and covariance within 5 standard errors.
  std::mt19937_64 rng(5);
  const int n = 3, S = 400000;
  StepRecord e = randomStep(n, rng);
  InteractingModels::combine(n, e);
  Eigen::LLT<Eigen::Matrix<double, 9, 9>> L[n];
  for (int j = 0; j < n; ++j)
    L[j].compute(e.Pm[j].topLeftCorner<9, 9>());
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Eigen::Matrix<double, 9, 1> m = Eigen::Matrix<double, 9, 1>::Zero();
  Eigen::Matrix<double, 9, 9> C = Eigen::Matrix<double, 9, 9>::Zero();
  for (int s = 0; s < S; ++s) {
    const double r = U(rng);
    int j = 0;
    for (double acc = e.mu[0]; r > acc && j < n - 1; acc += e.mu[++j]) {
    }
    Eigen::Matrix<double, 9, 1> w;
    for (int i = 0; i < 9; ++i)
      w[i] = N(rng);
    const Eigen::Matrix<double, 9, 1> x = e.xm[j].head<9>() + L[j].matrixL() * w;
    m += x / S;
    C += x * x.transpose() / S;
  }
  C -= m * m.transpose();
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(e.x[i], m[i], 5.0 * std::sqrt(e.P(i, i) / S)) << i;
    for (int k = 0; k < 9; ++k)
      EXPECT_NEAR(e.P(i, k), C(i, k), 5.0 * std::sqrt((e.P(i, i) * e.P(k, k) + e.P(i, k) * e.P(i, k)) * 2.0 / S))
          << i << " " << k;
  }
  // One model: its own moments.
  StepRecord one = randomStep(1, rng);
  InteractingModels::combine(1, one);
  EXPECT_EQ(one.x, one.xm[0]);
  EXPECT_EQ(one.P, one.Pm[0]);
}

TEST(TargetInteractingModels, ModeProbabilitiesFollowBayesRule)
{
  // mu_j+ = mu_j N(y_j; 0, S_j) / sum_i mu_i N(y_i; 0, S_i), the densities evaluated in full (2 pi and det).
  const double mu0[3] = {0.2, 0.5, 0.3};
  const double y2[3] = {1.0, 4.0, 0.25}, detS[3] = {0.5, 2.0, 0.1}; // y^T S^-1 y and det S of each model
  double logLik[3], mu[3], p[3], sp = 0.0;
  for (int j = 0; j < 3; ++j) {
    logLik[j] = -0.5 * y2[j] - 0.5 * std::log(detS[j]); // the estimator's form: the 2 pi is common to the models
    p[j] = mu0[j] * std::exp(-0.5 * y2[j]) / std::sqrt(std::pow(2.0 * M_PI, 3) * detS[j]);
    sp += p[j];
    mu[j] = mu0[j];
  }
  InteractingModels::updateProbabilities(3, logLik, mu);
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(mu[j], p[j] / sp, 1e-15) << j;
  // Log-likelihoods far below the smallest double's logarithm (a far outlier) give the same probabilities as the
  // shifted ones: only their differences matter (to the rounding of 1e5, 2e-11, in each difference).
  double far[3], muFar[3];
  for (int j = 0; j < 3; ++j) {
    far[j] = logLik[j] - 1e5;
    muFar[j] = mu0[j];
  }
  InteractingModels::updateProbabilities(3, far, muFar);
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(muFar[j], p[j] / sp, 1e-9) << j;
  // One model: probability 1, unchanged.
  double one = 1.0;
  InteractingModels::updateProbabilities(1, logLik, &one);
  EXPECT_EQ(one, 1.0);
}

TEST(TargetInteractingModels, InitialProbabilitiesShareThePriorOfTheManoeuvre)
{
  Config cfg; // quiet, two harmonic models, the periodic model, rest
  cfg.manoeuvreFrequencies = {0.7, 1.4};
  ModelBank bank;
  bank.configure(cfg);
  double mu[kMaxModels];
  InteractingModels::initialProbabilities(bank, mu);
  EXPECT_DOUBLE_EQ(mu[0], 1.0 - InteractingModels::priorManoeuvre);
  EXPECT_DOUBLE_EQ(mu[1], InteractingModels::priorManoeuvre / 2);
  EXPECT_DOUBLE_EQ(mu[2], InteractingModels::priorManoeuvre / 2);
  EXPECT_EQ(mu[3], 0.0); // the periodic model, before a fitted frequency
  EXPECT_EQ(mu[4], 0.0); // the rest model is earned
  EXPECT_NEAR(mu[0] + mu[1] + mu[2] + mu[3] + mu[4], 1.0, 1e-15);
  // No probability flows into the periodic model before a fitted frequency; after one it takes its share.
  InteractingModels imm;
  imm.configure(cfg, bank);
  StepRecord from, to;
  for (int j = 0; j < bank.size(); ++j) {
    from.mu[j] = mu[j];
    from.Pm[j] = Mat12::Identity();
  }
  imm.predict(bank, from, Vec3::Zero(), to);
  EXPECT_EQ(to.mu[3], 0.0);
  EXPECT_NEAR(to.mu[0] + to.mu[1] + to.mu[2] + to.mu[4], 1.0, 1e-15);
  bank.setFittedFrequency(1.2);
  imm.predict(bank, from, Vec3::Zero(), to);
  EXPECT_GT(to.mu[3], 0.0); // the Markov chain's switch into it
  InteractingModels::initialProbabilities(bank, mu);
  for (int j = 1; j <= 3; ++j)
    EXPECT_DOUBLE_EQ(mu[j], InteractingModels::priorManoeuvre / 3) << j;
  cfg.interactingModels = false;
  cfg.manoeuvreFrequencies = {1.0};
  bank.configure(cfg);
  InteractingModels::initialProbabilities(bank, mu);
  EXPECT_EQ(mu[0], 1.0);
}
