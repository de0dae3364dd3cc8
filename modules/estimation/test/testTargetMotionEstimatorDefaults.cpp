// vpTargetMotionEstimator with its default configuration (the quiet Singer model, one adaptive harmonic model and
// the rest model): the declared defaults, reset() and setConfig(), and the filter's consistency against the simulated
// truth on a gate (a harmonic target) and on a target at rest.
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include <visp3/core/vpException.h>

#include "targetMotionTestSupport.h"

TEST(TargetMotionEstimatorDefaults, DefaultsAreTheFlightConfiguration)
{
  const vpTargetMotionEstimatorConfig cfg;
  EXPECT_NO_THROW(cfg.validate());
  EXPECT_EQ(cfg.tau, 1.0);
  EXPECT_EQ(cfg.sigmaAcceleration, 6.0);
  EXPECT_EQ(cfg.sigmaAccelerationQuiet, 2.0);
  EXPECT_EQ(cfg.motionModel, vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC);
  EXPECT_EQ(cfg.sigmaJerkHarmonic, 1.0);
  EXPECT_TRUE(cfg.adaptiveFrequency);
  EXPECT_EQ(cfg.manoeuvreFrequencies, std::vector<double>({1.0}));
  EXPECT_EQ(cfg.frequencyWindow, 8.0);
  EXPECT_EQ(cfg.minPeriodicFraction, 0.5);
  EXPECT_EQ(cfg.sigmaJerkPeriodic, 0.1);
  EXPECT_TRUE(cfg.interactingModels);
  EXPECT_TRUE(cfg.restModel);
  EXPECT_EQ(cfg.sigmaDriftRest, 0.01);
  EXPECT_EQ(cfg.restEntryRate, 1e-4);
  const vpTargetMotionEstimator e;
  EXPECT_EQ(e.getManoeuvreFrequency(), 1.0);
}

TEST(TargetMotionEstimatorDefaults, ResetAndSetConfigRestartTheFilter)
{
  // A replay after reset() or setConfig() gives exactly what a new estimator gives: the adapted frequency, the mode
  // probabilities and the history are all forgotten.
  Script s;
  s.cfg = vpTargetMotionEstimatorConfig();
  std::vector<Measurement> z;
  for (int k = 0; k < 80; ++k)
    z.push_back(s.meas(k));
  auto replay = [&](vpTargetMotionEstimator &e) {
    for (int k = 0; k < 80; ++k) {
      s.propagate(e, k);
      e.update(z[k].n, z[k].r, k % 5 == 0 && k > 5 ? 2u : 0u);
    }
  };
  vpTargetMotionEstimator fresh(s.cfg), reused(s.cfg), reconfigured(s.cfg);
  replay(fresh);
  const Snapshot expected(fresh);
  const double frequency = fresh.getManoeuvreFrequency(), rest = fresh.getRestProbability();
  replay(reused);
  reused.reset();
  EXPECT_FALSE(reused.isInitialised());
  EXPECT_EQ(reused.getManoeuvreFrequency(), 1.0);
  replay(reused);
  EXPECT_TRUE(Snapshot(reused) == expected);
  EXPECT_EQ(reused.getManoeuvreFrequency(), frequency);
  EXPECT_EQ(reused.getRestProbability(), rest);
  vpTargetMotionEstimatorConfig other = singerImmConfig();
  reconfigured.setConfig(other);
  replay(reconfigured);
  reconfigured.setConfig(s.cfg);
  replay(reconfigured);
  EXPECT_TRUE(Snapshot(reconfigured) == expected);
  EXPECT_EQ(reconfigured.getManoeuvreFrequency(), frequency);
  // An invalid configuration is refused and changes nothing.
  vpTargetMotionEstimatorConfig bad;
  bad.manoeuvreFrequencies = {1.0, 0.0}; // adaptiveFrequency needs frequencies > 0
  EXPECT_THROW(reconfigured.setConfig(bad), vpException);
  EXPECT_TRUE(Snapshot(reconfigured) == expected);
}

namespace {
/*!
  NEES of [p, v_T] of the default filter on \p target seen by vpCameraSensorModel (1 px, 3 % of the range, the
  filter's own noise) from a vehicle following 3 m behind, over \p runs seeds of 20 s, from t = 5 s (after the
  frequency estimate has settled): the mean over runs and steps, and the fraction of the steps above the 99 %
  quantile of chi-square(6).
*/
FlightResult defaultFilterNees(const vpSimulatedTarget &target, int runs, const char *name)
{
  const vpTargetMotionEstimatorConfig cfg;
  FlightResult mean;
  for (int m = 0; m < runs; ++m) {
    const FlightResult r = fly(cfg, target, 20.0, 0, false, 50u + static_cast<unsigned int>(m), 1.0, 0.03, 5.0);
    mean.neesMean += r.neesMean / runs;
    mean.neesAbove99 += r.neesAbove99 / runs;
    mean.rmsPosition += r.rmsPosition / runs;
    mean.rmsVelocity += r.rmsVelocity / runs;
    mean.rmsRaw += r.rmsRaw / runs;
    mean.meanStdPosition += r.meanStdPosition / runs;
    mean.meanStdVelocity += r.meanStdVelocity / runs;
  }
  std::printf(
      "[default filter, %s, 1 px / 3 %%, %d runs] NEES [p, v_T] (6 dof): mean %.2f, above the 99 %% quantile "
      "at %.1f %% of the steps | RMS position %.3f m (raw %.3f m, filter std %.3f m), velocity %.3f m/s (filter "
      "std %.3f m/s)\n",
      name, runs, mean.neesMean, 100.0 * mean.neesAbove99, mean.rmsPosition, mean.rmsRaw, mean.meanStdPosition,
      mean.rmsVelocity, mean.meanStdVelocity);
  return mean;
}

//! The filter's covariance covers its error: a consistent filter averages a NEES of 6 (6 dof) and exceeds the 99 %
//! quantile at 1 % of the steps; the bounds leave 25 % on the mean and 3 % on the tail for the deterministic motion
//! the models only approximate. And it is not uselessly pessimistic (a covariance 6 times too large in every
//! direction would average 1), and it filters: the position error is below that of the raw converted measurement.
void expectCovers(const FlightResult &r)
{
  EXPECT_LT(r.neesMean, 1.25 * 6.0);
  EXPECT_GT(r.neesMean, 1.0);
  EXPECT_LT(r.neesAbove99, 0.03);
  EXPECT_LT(r.rmsPosition, r.rmsRaw);
}
} // namespace

TEST(TargetMotionEstimatorDefaults, ConsistentOnAGate)
{
  vpColVector p0(3, 0.0);
  p0[2] = 1.0;
  const FlightResult r = defaultFilterNees(vpSimulatedTarget::gate(p0, 1.5, 2.0), 6, "gate 1.5 m, 2 m/s");
  expectCovers(r);
}

TEST(TargetMotionEstimatorDefaults, ConsistentOnATargetAtRest)
{
  vpColVector p0(3, 0.0);
  p0[2] = 1.0;
  const FlightResult r = defaultFilterNees(vpSimulatedTarget::stationary(p0), 6, "target at rest");
  expectCovers(r);
}
