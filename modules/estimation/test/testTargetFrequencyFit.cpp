// The frequency fit of vpTargetMotionEstimator (vpTargetFrequencyFit.h) against independent truths: the Cramer-Rao
// bound of the frequency of a sinusoid in white noise, no period found in noise or a drift, the window, dropouts.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "vpTargetFrequencyFit.h"

using namespace vpTargetEstimation;

namespace {
using Config = vpTargetMotionEstimatorConfig;

/*!
  Cramer-Rao bound of the standard deviation of the frequency [rad/s] of the fitted model (per axis i,
  y_i = c_i + d_i t + A dir_i cos(w t + phi) + white noise of std sigma), sampled at the times \p t: the (w, w) entry
  of the inverse Fisher information of (w, and c_i, d_i, alpha_i, beta_i per axis), the drift and the phase being
  nuisance parameters the fit estimates too. Without them (one axis, no drift) it is Rife and Boorstyn's
  12 sigma^2 / (A^2 dt^2 N (N^2 - 1)).
*/
double frequencyBound(const std::vector<double> &t, double w, double A, double phi, const Vec3 &dir, double sigma)
{
  Eigen::Matrix<double, 13, 13> J = Eigen::Matrix<double, 13, 13>::Zero();
  for (double tk : t) {
    for (int i = 0; i < 3; ++i) {
      Eigen::Matrix<double, 13, 1> g = Eigen::Matrix<double, 13, 1>::Zero();
      const double al = A * dir[i] * std::cos(phi), be = -A * dir[i] * std::sin(phi);
      g[0] = tk * (-al * std::sin(w * tk) + be * std::cos(w * tk));
      g[1 + 4 * i] = 1.0;
      g[2 + 4 * i] = tk;
      g[3 + 4 * i] = std::cos(w * tk);
      g[4 + 4 * i] = std::sin(w * tk);
      J += g * g.transpose() / (sigma * sigma);
    }
  }
  return std::sqrt(J.inverse()(0, 0));
}

//! Feeds \p fit the positions of a target oscillating along the unit \p dir at \p w (amplitude \p A, random phase
//! returned in \p phi) on top of the drift \p drift, with white noise \p sigma per axis, from step \p k0 to \p k1 - 1,
//! each sample kept with probability \p keep. Returns the times of the samples fed.
std::vector<double> feed(FrequencyFit &fit, std::mt19937 &rng, long long k0, long long k1, double dt, double w,
                         double A, const Vec3 &dir, const Vec3 &drift, double sigma, double keep = 1.0,
                         double *phiOut = nullptr)
{
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 2 * M_PI);
  const double phi = phase(rng);
  if (phiOut)
    *phiOut = phi;
  std::vector<double> times;
  for (long long k = k0; k < k1; ++k) {
    const double t = k * dt;
    if (u(rng) >= keep)
      continue;
    const Vec3 y =
        Vec3(4.0, -1.0, 1.5) + drift * t + A * std::cos(w * t + phi) * dir + Vec3(noise(rng), noise(rng), noise(rng));
    fit.add(k, y);
    times.push_back(t);
  }
  return times;
}
} // namespace

TEST(TargetFrequencyFit, ReachesTheCramerRaoBound)
{
  Config cfg; // window 8 s at 20 Hz: 161 samples
  const double A = 1.0, sigma = 0.2;
  struct Case
  {
    double w, keep;
    Vec3 dir, drift;
  };
  // Along x at rest; along a diagonal on top of a forward drift of 3 m/s (the S path) with 30 % of the samples lost.
  const Case cases[] = {{0.9, 1.0, Vec3(1, 0, 0), Vec3::Zero()},
                        {1.7, 1.0, Vec3(1, 0, 0), Vec3::Zero()},
                        {2.6, 1.0, Vec3(1, 0, 0), Vec3::Zero()},
                        {1.2, 0.7, Vec3(0, 1, 1).normalized(), Vec3(3, 0, 0)}};
  for (const Case &c : cases) {
    std::mt19937 rng(7);
    double se = 0.0, bias = 0.0, bound2 = 0.0;
    const int trials = 200;
    for (int i = 0; i < trials; ++i) {
      FrequencyFit fit(cfg);
      double phi = 0.0;
      const std::vector<double> t = feed(fit, rng, 0, 161, cfg.dt, c.w, A, c.dir, c.drift, sigma, c.keep, &phi);
      double est = 0.0;
      ASSERT_TRUE(fit.fit(160, est)) << c.w << " trial " << i;
      se += (est - c.w) * (est - c.w);
      bias += est - c.w;
      const double b = frequencyBound(t, c.w, A, phi, c.dir, sigma);
      bound2 += b * b;
    }
    const double rms = std::sqrt(se / trials), bound = std::sqrt(bound2 / trials);
    std::printf("[frequency fit %.1f rad/s, %.0f %% kept] rms error %.5f rad/s, bias %+.5f, Cramer-Rao bound %.5f "
                "(ratio %.2f)\n",
                c.w, 100 * c.keep, rms, bias / trials, bound, rms / bound);
    // The maximum-likelihood estimate is efficient at this signal-to-noise ratio: within 25 % of the bound (the
    // sampling error of an rms over 200 trials is 5 %), without a bias beyond its sampling error.
    EXPECT_LT(rms, 1.25 * bound) << c.w;
    EXPECT_GT(rms, 0.8 * bound) << c.w; // no estimator beats the bound: a check of the bound itself
    EXPECT_LT(std::fabs(bias / trials), 4.0 * rms / std::sqrt(trials)) << c.w;
  }
}

TEST(TargetFrequencyFit, GivesNoPeriodToNoiseOrADrift)
{
  Config cfg;
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    FrequencyFit rest(cfg), drift(cfg);
    feed(rest, rng, 0, 161, cfg.dt, 1.0, 0.0, Vec3(1, 0, 0), Vec3::Zero(), 0.2);          // at rest
    feed(drift, rng, 0, 161, cfg.dt, 1.0, 0.0, Vec3(1, 0, 0), Vec3(1.5, -0.5, 0.0), 0.2); // constant velocity
    double est = -1.0;
    EXPECT_FALSE(rest.fit(160, est));
    EXPECT_LT(rest.periodicFraction(), cfg.minPeriodicFraction);
    EXPECT_FALSE(drift.fit(160, est));
    EXPECT_EQ(est, -1.0); // unchanged
  }
}

TEST(TargetFrequencyFit, KeepsToItsWindow)
{
  Config cfg;
  std::mt19937 rng(5);
  FrequencyFit fit(cfg);
  // 20 s at 0.8 rad/s, then 10 s at 2.0 rad/s: the window (8 s) holds only the second.
  feed(fit, rng, 0, 400, cfg.dt, 0.8, 1.0, Vec3(1, 0, 0), Vec3::Zero(), 0.1);
  double est = 0.0;
  ASSERT_TRUE(fit.fit(399, est));
  EXPECT_NEAR(est, 0.8, 0.02);
  feed(fit, rng, 400, 600, cfg.dt, 2.0, 1.0, Vec3(1, 0, 0), Vec3::Zero(), 0.1);
  ASSERT_TRUE(fit.fit(599, est));
  EXPECT_NEAR(est, 2.0, 0.02);
  // Too few samples in the window (a long outage), or none after clear().
  EXPECT_FALSE(fit.fit(599 + 150, est));
  fit.clear();
  EXPECT_FALSE(fit.fit(599, est));
  // Fewer than kMinSamples, and half a period not spanned at the lowest frequency searched.
  FrequencyFit shortFit(cfg);
  feed(shortFit, rng, 0, FrequencyFit::kMinSamples - 1, cfg.dt, 2.0, 1.0, Vec3(1, 0, 0), Vec3::Zero(), 0.01);
  EXPECT_FALSE(shortFit.fit(FrequencyFit::kMinSamples - 2, est));
}

TEST(TargetFrequencyFit, SearchesTheConfiguredBand)
{
  Config cfg;
  std::mt19937 rng(9);
  FrequencyFit fast(cfg);
  feed(fast, rng, 0, 161, cfg.dt, 5.0, 1.0, Vec3(1, 0, 0), Vec3::Zero(), 0.05); // above maxManoeuvreFrequency
  double est = 0.0;
  if (fast.fit(160, est)) { // a sinusoid at the band's edge explains little of a faster one
    EXPECT_LE(est, cfg.maxManoeuvreFrequency);
    EXPECT_GE(est, cfg.minManoeuvreFrequency);
  }
  cfg.minManoeuvreFrequency = 1.5;
  FrequencyFit band(cfg);
  feed(band, rng, 0, 161, cfg.dt, 1.8, 1.0, Vec3(1, 0, 0), Vec3::Zero(), 0.05);
  ASSERT_TRUE(band.fit(160, est));
  EXPECT_NEAR(est, 1.8, 0.01);
}
