// Metrics of doc/simulator.md on a synthetic log whose values were computed by hand.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/quadrotor/vpFlightMetrics.h>

namespace {
vpFlightRecord rec(double t, double range, double u, double v, bool inFront)
{
  vpFlightRecord r;
  r.t = t;
  r.trueRange = range;
  r.trueU = u;
  r.trueV = v;
  r.trueInFront = inFront;
  r.cmd[0] = 9.81;
  return r;
}
} // namespace

TEST(FlightMetrics, SyntheticLogMatchesHandComputedValues)
{
  // Image 752 x 480, bound 557 x 336 centred: u in [97.5, 654.5], v in [72, 408].
  std::vector<vpFlightRecord> log;
  log.push_back(rec(0.0, 5.0, 376, 240, true));  // visible, in bound
  log.push_back(rec(0.5, 3.0, 10, 240, true));   // visible, out of bound
  log.push_back(rec(1.0, 1.8, 376, 240, false)); // behind: neither
  log.push_back(rec(1.5, 2.05, 700, 100, true)); // visible, out of bound
  log.push_back(rec(2.0, 2.02, 376, 240, true)); // visible, in bound
  log[1].v[0] = 3.0;
  log[1].v[1] = 4.0;    // speed 5, relative speed 5
  log[1].rpy[0] = -0.5; // roll 28.6479 deg
  log[3].rpy[1] = 0.3;  // pitch 17.1887 deg
  log[3].v[0] = 1.0;
  log[3].targetVel[0] = 0.9; // relative speed 0.1 < 0.2
  log[4].v[1] = 0.15;        // relative speed 0.15
  log[2].cmd[1] = NAN;       // one non-finite command
  const double ms[] = {1, 2, 3, 4, 100};
  for (int i = 0; i < 5; ++i)
    log[i].solveMs = ms[i];

  const vpFlightMetrics m = vpFlightMetrics::compute(log, 2.0, 752, 480, 557, 336);
  EXPECT_DOUBLE_EQ(m.visibleFraction, 0.8);
  EXPECT_DOUBLE_EQ(m.inBoundFraction, 0.4);
  EXPECT_DOUBLE_EQ(m.maxSpeed, 5.0);
  EXPECT_NEAR(m.maxRollDeg, 28.64788976, 1e-6);
  EXPECT_NEAR(m.maxPitchDeg, 17.18873385, 1e-6);
  EXPECT_NEAR(m.overshoot, 0.2, 1e-12);
  EXPECT_NEAR(m.finalRangeError, (0.2 + 0.05 + 0.02) / 3.0, 1e-12); // t >= 1.0
  EXPECT_DOUBLE_EQ(m.settleTime, 1.5);                              // step 2 has |r - r*| = 0.2 >= 0.1
  EXPECT_DOUBLE_EQ(m.minRange, 1.8);
  EXPECT_EQ(m.nanCommands, 1);
  EXPECT_DOUBLE_EQ(m.solveMsMedian, 3.0);
  EXPECT_DOUBLE_EQ(m.solveMsP99, 100.0); // nearest rank ceil(0.99 * 5) = 5

  const std::string json = m.toJson();
  for (const char *key :
       {"visible_fraction", "in_bound_fraction", "max_speed_mps", "max_roll_deg", "max_pitch_deg", "overshoot_m",
        "final_range_error_m", "settle_time_s", "min_range_m", "nan_commands", "solve_ms_median", "solve_ms_p99"})
    EXPECT_NE(json.find(std::string("\"") + key + "\""), std::string::npos) << key;
}

TEST(FlightMetrics, NeverSettlingGivesNull)
{
  std::vector<vpFlightRecord> log = {rec(0.0, 2.0, 376, 240, true), rec(0.05, 2.5, 376, 240, true)};
  const vpFlightMetrics m = vpFlightMetrics::compute(log, 2.0, 752, 480, 557, 336);
  EXPECT_LT(m.settleTime, 0.0);
  EXPECT_NE(m.toJson().find("\"settle_time_s\": null"), std::string::npos);
  EXPECT_DOUBLE_EQ(m.overshoot, 0.0);
}

TEST(FlightMetrics, RejectsEmptyLogAndBadSizes)
{
  EXPECT_THROW(vpFlightMetrics::compute({}, 2.0, 752, 480, 557, 336), vpException);
  std::vector<vpFlightRecord> log = {rec(0.0, 2.0, 376, 240, true)};
  EXPECT_THROW(vpFlightMetrics::compute(log, 0.0, 752, 480, 557, 336), vpException);
  EXPECT_THROW(vpFlightMetrics::compute(log, 2.0, 752, 480, 0, 336), vpException);
}
