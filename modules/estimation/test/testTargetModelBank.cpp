// The model bank of vpTargetMotionEstimator (vpTargetModelBank.h): the models each configuration builds, the centre
// frequency of the harmonic models, their re-centring against the closed-form harmonic transition, and the adaptive
// frequency on an oscillating estimate (for a harmonic motion E|a|^2 / E|v - E v|^2 = omega^2).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "vpTargetModelBank.h"

using namespace vpTargetEstimation;

namespace {
using Config = vpTargetMotionEstimatorConfig;

//! The (a, j) block of the harmonic transition over T: [[cos wT, sin wT / w], [-w sin wT, cos wT]] (per axis).
void expectHarmonicTransition(const Mat12 &Phi, double w, double T)
{
  EXPECT_NEAR(Phi(6, 6), std::cos(w * T), 1e-13) << w;
  EXPECT_NEAR(Phi(6, 9), std::sin(w * T) / w, 1e-13) << w;
  EXPECT_NEAR(Phi(9, 6), -w * std::sin(w * T), 1e-12) << w;
  EXPECT_NEAR(Phi(9, 9), std::cos(w * T), 1e-13) << w;
}

/*!
  Feeds \p bank \p seconds of the estimate of a target oscillating along x at \p w with velocity amplitude \p V
  around a mean velocity (1, 0.5, 0): v = vbar + V sin(w t) e_x, a = V w cos(w t) e_x.
  \return the centre frequency averaged over the second half of the run: the exponential averages of sin^2 and
  cos^2 ripple in antiphase at 2 w (by 1 / sqrt(1 + (2 w tau)^2), 20 % at 0.6 rad/s), the average over whole
  periods does not.
*/
double oscillate(ModelBank &bank, double w, double V, double seconds, double dt)
{
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k * dt < seconds; ++k) {
    const double t = k * dt;
    Vec12 x = Vec12::Zero();
    x.segment<3>(3) = Vec3(1.0 + V * std::sin(w * t), 0.5, 0.0);
    x.segment<3>(6) = Vec3(V * w * std::cos(w * t), 0.0, 0.0);
    bank.adaptFrequency(x);
    if (t >= seconds / 2) {
      sum += bank.centreFrequency();
      ++n;
    }
  }
  return sum / n;
}
} // namespace

TEST(TargetModelBank, EachConfigurationBuildsItsModels)
{
  Config cfg; // the default: quiet Singer, one adaptive harmonic model, rest
  ModelBank bank;
  bank.configure(cfg);
  ASSERT_EQ(bank.size(), 3);
  EXPECT_EQ(bank.model(0).kind, ModelSpec::ACCELERATION);
  EXPECT_EQ(bank.model(0).sigma, cfg.sigmaAccelerationQuiet);
  EXPECT_FALSE(bank.model(0).manoeuvring);
  EXPECT_EQ(bank.model(1).kind, ModelSpec::HARMONIC);
  EXPECT_EQ(bank.model(1).sigma, cfg.sigmaJerkHarmonic);
  EXPECT_TRUE(bank.model(1).manoeuvring);
  EXPECT_EQ(bank.model(2).kind, ModelSpec::REST);
  EXPECT_EQ(bank.model(2).sigma, cfg.sigmaDriftRest);
  EXPECT_FALSE(bank.model(2).manoeuvring);
  EXPECT_EQ(bank.restIndex(), 2);
  EXPECT_EQ(bank.manoeuvringCount(), 1);
  EXPECT_TRUE(bank.anyJerk());
  EXPECT_DOUBLE_EQ(bank.alpha(), 1.0 / cfg.tau);

  // A fixed bank of three frequencies, no rest model.
  cfg.adaptiveFrequency = false;
  cfg.restModel = false;
  cfg.manoeuvreFrequencies = {0.5, 1.0, 2.0};
  bank.configure(cfg);
  ASSERT_EQ(bank.size(), 4);
  EXPECT_EQ(bank.restIndex(), -1);
  EXPECT_EQ(bank.manoeuvringCount(), 3);
  for (int j = 1; j <= 3; ++j) {
    EXPECT_EQ(bank.model(j).kind, ModelSpec::HARMONIC);
    EXPECT_DOUBLE_EQ(bank.model(j).omega, cfg.manoeuvreFrequencies[j - 1]);
    expectHarmonicTransition(bank.transition(j), cfg.manoeuvreFrequencies[j - 1], cfg.dt);
  }

  // The Singer IMM; the single Singer filter (its one model is the manoeuvring one); the jerk models.
  cfg.motionModel = Config::MOTION_SINGER_ACCELERATION;
  bank.configure(cfg);
  ASSERT_EQ(bank.size(), 2);
  EXPECT_EQ(bank.model(0).sigma, cfg.sigmaAccelerationQuiet);
  EXPECT_EQ(bank.model(1).sigma, cfg.sigmaAcceleration);
  EXPECT_FALSE(bank.anyJerk());
  EXPECT_EQ(bank.centreFrequency(), 0.0);
  cfg.interactingModels = false;
  cfg.restModel = true; // IMM only: ignored
  bank.configure(cfg);
  ASSERT_EQ(bank.size(), 1);
  EXPECT_TRUE(bank.model(0).manoeuvring);
  EXPECT_EQ(bank.model(0).sigma, cfg.sigmaAcceleration);
  EXPECT_EQ(bank.restIndex(), -1);
  cfg.interactingModels = true;
  cfg.restModel = false;
  cfg.motionModel = Config::MOTION_SINGER_JERK;
  bank.configure(cfg);
  EXPECT_EQ(bank.model(0).kind, ModelSpec::JERK);
  EXPECT_EQ(bank.model(0).sigma, cfg.sigmaJerkQuiet);
  EXPECT_EQ(bank.model(1).sigma, cfg.sigmaJerk);
  cfg.motionModel = Config::MOTION_MANOEUVRE_JERK;
  bank.configure(cfg);
  EXPECT_EQ(bank.model(0).kind, ModelSpec::ACCELERATION);
  EXPECT_EQ(bank.model(1).kind, ModelSpec::JERK);
}

TEST(TargetModelBank, RecentringKeepsTheRatiosOfTheFrequencies)
{
  Config cfg;
  cfg.adaptiveFrequency = false;
  cfg.manoeuvreFrequencies = {0.5, 2.0};
  ModelBank bank;
  bank.configure(cfg);
  EXPECT_NEAR(bank.centreFrequency(), 1.0, 1e-15); // geometric mean
  bank.setCentreFrequency(1.5);
  EXPECT_EQ(bank.centreFrequency(), 1.5);
  EXPECT_NEAR(bank.model(1).omega, 0.75, 1e-15);
  EXPECT_NEAR(bank.model(2).omega, 3.0, 1e-15);
  expectHarmonicTransition(bank.transition(1), 0.75, cfg.dt);
  expectHarmonicTransition(bank.transition(2), 3.0, cfg.dt);
  bank.setCentreFrequency(0.0); // ignored
  EXPECT_EQ(bank.centreFrequency(), 1.5);
  bank.reset();
  EXPECT_NEAR(bank.centreFrequency(), 1.0, 1e-15);
  expectHarmonicTransition(bank.transition(2), 2.0, cfg.dt);
}

TEST(TargetModelBank, AdaptiveFrequencyFindsTheOscillation)
{
  Config cfg; // adaptive, from 1 rad/s, moments averaged over 4 s
  for (double w : {0.6, 1.33, 2.2}) {
    ModelBank bank;
    bank.configure(cfg);
    // The running mean of the velocity follows a slow oscillation in part (a first-order low-pass of time constant
    // tau): v - E v keeps omega tau / sqrt(1 + (omega tau)^2) of the amplitude, so the estimate tends to
    // sqrt(omega^2 + 1 / tau^2) (8 % above omega at 0.6 rad/s, 0.9 % at 2.2 rad/s). 3 %: the second-order effect of the
    // ripple and the 2 % step of the re-centring.
    const double mean = oscillate(bank, w, 1.0, 60.0, cfg.dt);
    const double expected = std::sqrt(w * w + 1.0 / (cfg.frequencyTimeConstant * cfg.frequencyTimeConstant));
    std::printf("[adaptive frequency, %.2f rad/s] mean centre %.4f rad/s, expected %.4f rad/s\n", w, mean, expected);
    EXPECT_NEAR(mean / expected, 1.0, 0.03) << w;
    expectHarmonicTransition(bank.transition(1), bank.model(1).omega, cfg.dt);
  }
  // Clamped to [minManoeuvreFrequency, maxManoeuvreFrequency].
  ModelBank fast, slow, quiet;
  fast.configure(cfg);
  quiet.configure(cfg);
  oscillate(fast, 8.0, 1.0, 40.0, cfg.dt);
  EXPECT_DOUBLE_EQ(fast.centreFrequency(), cfg.maxManoeuvreFrequency);
  Config slowCfg = cfg;
  slowCfg.minManoeuvreFrequency = 0.9;
  slow.configure(slowCfg);
  oscillate(slow, 0.5, 1.0, 40.0, cfg.dt);
  EXPECT_DOUBLE_EQ(slow.centreFrequency(), slowCfg.minManoeuvreFrequency);
  // An oscillation of 0.2 m/s (0.14 m/s RMS, below 0.3 m/s) is no manoeuvre: the bank stays.
  oscillate(quiet, 2.0, 0.2, 40.0, cfg.dt);
  EXPECT_DOUBLE_EQ(quiet.centreFrequency(), 1.0);
  // reset() forgets the estimate.
  fast.reset();
  EXPECT_DOUBLE_EQ(fast.centreFrequency(), 1.0);
  // Without adaptiveFrequency the bank stays where it was configured.
  cfg.adaptiveFrequency = false;
  ModelBank fixed;
  fixed.configure(cfg);
  oscillate(fixed, 2.2, 1.0, 40.0, cfg.dt);
  EXPECT_DOUBLE_EQ(fixed.centreFrequency(), 1.0);
}
