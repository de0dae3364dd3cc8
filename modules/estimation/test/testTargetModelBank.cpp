// The model bank of vpTargetMotionEstimator (vpTargetModelBank.h): the models each configuration builds, the centre
// frequency of the harmonic models and the periodic model, their re-centring against the closed-form harmonic
// transition, clamped to the configured band.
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

} // namespace

TEST(TargetModelBank, EachConfigurationBuildsItsModels)
{
  Config cfg; // the default: quiet Singer, one adaptive harmonic model and the periodic model, rest
  ModelBank bank;
  bank.configure(cfg);
  ASSERT_EQ(bank.size(), 4);
  EXPECT_TRUE(bank.adaptive());
  EXPECT_EQ(bank.model(0).kind, ModelSpec::ACCELERATION);
  EXPECT_EQ(bank.model(0).sigma, cfg.sigmaAccelerationQuiet);
  EXPECT_FALSE(bank.model(0).manoeuvring);
  EXPECT_EQ(bank.model(1).kind, ModelSpec::HARMONIC);
  EXPECT_EQ(bank.model(1).sigma, cfg.sigmaJerkHarmonic);
  EXPECT_TRUE(bank.model(1).manoeuvring);
  EXPECT_EQ(bank.model(2).kind, ModelSpec::HARMONIC); // the periodic model, at the same frequency
  EXPECT_EQ(bank.model(2).sigma, cfg.sigmaJerkPeriodic);
  EXPECT_EQ(bank.model(2).omega, bank.model(1).omega);
  EXPECT_TRUE(bank.model(2).manoeuvring);
  EXPECT_EQ(bank.model(3).kind, ModelSpec::REST);
  EXPECT_EQ(bank.model(3).sigma, cfg.sigmaDriftRest);
  EXPECT_FALSE(bank.model(3).manoeuvring);
  EXPECT_EQ(bank.restIndex(), 3);
  EXPECT_EQ(bank.manoeuvringCount(), 2);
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

TEST(TargetModelBank, PeriodicModelFollowsTheCentreWithinTheBand)
{
  Config cfg; // adaptive: harmonic 1 rad/s and the periodic model
  cfg.manoeuvreFrequencies = {0.5, 2.0};
  ModelBank bank;
  bank.configure(cfg);
  ASSERT_EQ(bank.size(), 5);                    // quiet, 0.5, 2.0, periodic, rest
  EXPECT_NEAR(bank.model(3).omega, 1.0, 1e-15); // the periodic model sits at the centre
  bank.setCentreFrequency(1.5);
  EXPECT_NEAR(bank.model(1).omega, 0.75, 1e-15);
  EXPECT_NEAR(bank.model(2).omega, 3.0, 1e-15);
  EXPECT_NEAR(bank.model(3).omega, 1.5, 1e-15);
  expectHarmonicTransition(bank.transition(3), 1.5, cfg.dt);
  // Clamped to [minManoeuvreFrequency, maxManoeuvreFrequency].
  bank.setCentreFrequency(8.0);
  EXPECT_EQ(bank.centreFrequency(), cfg.maxManoeuvreFrequency);
  expectHarmonicTransition(bank.transition(3), cfg.maxManoeuvreFrequency, cfg.dt);
  bank.setCentreFrequency(0.01);
  EXPECT_EQ(bank.centreFrequency(), cfg.minManoeuvreFrequency);
  // The periodic model is admitted once a fitted frequency was set, until reset().
  EXPECT_EQ(bank.periodicIndex(), 3);
  EXPECT_FALSE(bank.admits(3));
  EXPECT_TRUE(bank.admits(1));
  bank.setFittedFrequency(1.1);
  EXPECT_TRUE(bank.admits(3));
  EXPECT_NEAR(bank.model(3).omega, 1.1, 1e-15);
  bank.reset();
  EXPECT_FALSE(bank.admits(3));
  EXPECT_NEAR(bank.centreFrequency(), 1.0, 1e-15);
  // Without adaptiveFrequency, or without the IMM, no periodic model.
  cfg.adaptiveFrequency = false;
  bank.configure(cfg);
  EXPECT_FALSE(bank.adaptive());
  EXPECT_EQ(bank.size(), 4);
  EXPECT_EQ(bank.model(3).kind, ModelSpec::REST);
  Config single;
  single.interactingModels = false;
  bank.configure(single);
  EXPECT_EQ(bank.size(), 1);
  EXPECT_TRUE(bank.adaptive()); // the single harmonic model follows the fit
}
