// Metrics of doc/simulator.md on a synthetic log whose values were computed by hand; the log.csv a record writes.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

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
  r.cmd[0] = vpStandardGravity;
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
  log[3].targetVel[0] = 0.9;                            // relative speed 0.1 < 0.2
  log[4].v[1] = 0.15;                                   // relative speed 0.15
  log[2].cmd[1] = NAN;                                  // one non-finite command
  log[1].solverFallback = log[3].solverFallback = true; // two steps finished by the fallback solver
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
  EXPECT_EQ(m.solverFallbacks, 2);
  EXPECT_DOUBLE_EQ(m.solveMsMedian, 3.0);
  EXPECT_DOUBLE_EQ(m.solveMsP99, 100.0); // nearest rank ceil(0.99 * 5) = 5

  const std::string json = m.toJson();
  for (const char *key : {"visible_fraction", "in_bound_fraction", "max_speed_mps", "max_roll_deg", "max_pitch_deg",
                          "overshoot_m", "final_range_error_m", "settle_time_s", "min_range_m", "nan_commands",
                          "solver_fallbacks", "solve_ms_median", "solve_ms_p99"})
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

// Terminal stage on a log laid out by hand: the speed peaks at step 40 (the braking starts) and the flight settles at
// step 120 (|r - r*| < 0.1 m, at rest, from then on), so the terminal stage is steps 40..120. Outside it the pitch
// swings by +-20 deg (excluded). Inside: +10 -> -10 deg (the brake), up to +2 deg (the return past level) with a
// 0.3 deg wiggle at the top (under the 0.5 deg hysteresis: not a turning point), down to 0: runs 20, 12, 2.
TEST(FlightMetrics, TerminalPitchVariationAndOscillationOverTheBraking)
{
  const double deg = M_PI / 180.0;
  std::vector<vpFlightRecord> log;
  for (int k = 0; k < 200; ++k) {
    vpFlightRecord r = rec(0.05 * k, k < 120 ? 2.5 : 2.0, 376, 240, true);
    r.v[0] = k < 90 ? 5.0 - 0.1 * std::abs(k - 40) : 0.0;
    double p = (k % 2 ? 20.0 : -20.0); // outside the terminal stage
    if (k >= 40 && k <= 120) {
      if (k <= 60)
        p = 10.0 - (k - 40); // +10 .. -10
      else if (k <= 66)
        p = -10.0 + 2.0 * (k - 60); // .. +2
      else if (k == 67)
        p = 1.7;
      else if (k == 68)
        p = 2.0;
      else if (k == 69)
        p = 1.0;
      else
        p = 0.0;
    }
    r.rpy[1] = p * deg;
    log.push_back(r);
  }
  const vpFlightMetrics m = vpFlightMetrics::compute(log, 2.0, 752, 480, 557, 336);
  ASSERT_DOUBLE_EQ(m.settleTime, 0.05 * 120);
  EXPECT_NEAR(m.terminalPitchVariationDeg, 20.0 + 12.0 + 0.3 + 0.3 + 2.0, 1e-9);
  EXPECT_NEAR(m.terminalPitchOscillationDeg, 2.0, 1e-9);
  const std::string json = m.toJson();
  for (const char *key : {"terminal_pitch_variation_deg", "terminal_pitch_oscillation_deg", "room_violations"})
    EXPECT_NE(json.find(std::string("\"") + key + "\""), std::string::npos) << key;

  // A pitch zigzag of +-8 deg after the peak speed is an oscillation of 16 deg; a monotone pitch has none. A flight
  // that never settles is its own terminal stage from the peak speed on (here the first step).
  std::vector<vpFlightRecord> zig, mono;
  for (int k = 0; k < 20; ++k) {
    zig.push_back(rec(0.05 * k, 9.0, 376, 240, true));
    zig.back().v[0] = 3.0 - 0.1 * k;
    zig.back().rpy[1] = (k == 0 ? 0.0 : (k % 2 ? 8.0 : -8.0)) * deg;
    mono.push_back(zig.back());
    mono.back().rpy[1] = -0.5 * k * deg;
  }
  const vpFlightMetrics z = vpFlightMetrics::compute(zig, 2.0, 752, 480, 557, 336);
  EXPECT_NEAR(z.terminalPitchOscillationDeg, 16.0, 1e-9);
  EXPECT_NEAR(z.terminalPitchVariationDeg, 8.0 + 18 * 16.0, 1e-9);
  const vpFlightMetrics f = vpFlightMetrics::compute(mono, 2.0, 752, 480, 557, 336);
  EXPECT_NEAR(f.terminalPitchVariationDeg, 9.5, 1e-9);
  EXPECT_DOUBLE_EQ(f.terminalPitchOscillationDeg, 0.0);
}

TEST(FlightMetrics, RoomViolationsCountStepsOutsideTheWalls)
{
  std::vector<vpFlightRecord> log;
  const double pos[][3] = {{1, 0, 1}, {5.2, 0, 1}, {4.99, -2.1, 2.9}, {2, 2.2, 1}, {2, 0, -0.1}, {0, -2.15, 3}};
  for (const auto &p : pos) {
    log.push_back(rec(0.05 * log.size(), 2.0, 376, 240, true));
    for (int i = 0; i < 3; ++i)
      log.back().p[i] = p[i];
  }
  const vpColVector lo{0.0, -2.15, 0.0}, hi{5.0, 2.15, 3.0};
  EXPECT_EQ(vpFlightMetrics::countRoomViolations(log, lo, hi), 3); // x 5.2, y 2.2, z -0.1; walls themselves inside
  EXPECT_THROW(vpFlightMetrics::countRoomViolations(log, hi, lo), vpException);
  EXPECT_THROW(vpFlightMetrics::countRoomViolations(log, vpColVector(2), hi), vpException);
}

// vpFlightRecord::writeCsv(): the header is the column list of doc/simulator.md (log.csv), written here by hand, and
// each row holds the record's values in that order (booleans as 0/1). The values have at most 10 significant digits,
// which the CSV keeps exactly.
TEST(FlightRecord, WriteCsvWritesTheDocumentedColumnsAndTheValues)
{
  const std::vector<std::string> documented = {"t",        "x",          "y",          "z",          "vx",
                                               "vy",       "vz",         "qx",         "qy",         "qz",
                                               "qw",       "roll",       "pitch",      "yaw",        "wx",
                                               "wy",       "wz",         "thrust",     "target_x",   "target_y",
                                               "target_z", "target_vx",  "target_vy",  "target_vz",  "true_in_front",
                                               "true_u",   "true_v",     "true_range", "meas_valid", "meas_u",
                                               "meas_v",   "meas_range", "cmd_c",      "cmd_wx",     "cmd_wy",
                                               "cmd_wz",   "solve_ms",   "solve_ok"};
  EXPECT_EQ(vpFlightRecord::csvColumns(), documented);
  vpFlightRecord a;
  a.t = 0.05;
  const double p[3] = {1.5, -2.25, 3.125}, v[3] = {0.5, 4.0, -0.75}, q[4] = {0.0, 0.6, 0.0, 0.8};
  const double rpy[3] = {0.01, -0.02, 1.5}, w[3] = {0.1, 0.2, -0.3}, tg[3] = {20.0, 0.5, 1.0}, tv[3] = {1.0, 0.0, 0.0};
  const double cmd[4] = {9.5, -0.4, 0.3, 0.125};
  std::copy(p, p + 3, a.p);
  std::copy(v, v + 3, a.v);
  std::copy(q, q + 4, a.q);
  std::copy(rpy, rpy + 3, a.rpy);
  std::copy(w, w + 3, a.w);
  std::copy(tg, tg + 3, a.target);
  std::copy(tv, tv + 3, a.targetVel);
  std::copy(cmd, cmd + 4, a.cmd);
  a.thrust = 9.75;
  a.trueInFront = true;
  a.trueU = 376.5;
  a.trueV = 239.25;
  a.trueRange = 18.5;
  a.measValid = false;
  a.measU = 377.0;
  a.measV = 240.0;
  a.measRange = 18.25;
  a.solveMs = 1.234567891;
  a.solveOk = true;
  vpFlightRecord b; // the defaults
  std::ostringstream os;
  vpFlightRecord::writeCsv(os, {a, b});
  std::istringstream in(os.str());
  std::string header, row1, row2, extra;
  ASSERT_TRUE(std::getline(in, header));
  ASSERT_TRUE(std::getline(in, row1));
  ASSERT_TRUE(std::getline(in, row2));
  EXPECT_FALSE(std::getline(in, extra)) << "one line per record";
  std::string joined;
  for (size_t i = 0; i < documented.size(); ++i)
    joined += (i ? "," : "") + documented[i];
  EXPECT_EQ(header, joined);
  auto cells = [](const std::string &line) {
    std::vector<double> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');)
      c.push_back(std::stod(x));
    return c;
  };
  const std::vector<double> expected1 = {0.05,  1.5,   -2.25, 3.125, 0.5, 4.0,   -0.75,       0.0,  0.6,  0.0,
                                         0.8,   0.01,  -0.02, 1.5,   0.1, 0.2,   -0.3,        9.75, 20.0, 0.5,
                                         1.0,   1.0,   0.0,   0.0,   1.0, 376.5, 239.25,      18.5, 0.0,  377.0,
                                         240.0, 18.25, 9.5,   -0.4,  0.3, 0.125, 1.234567891, 1.0};
  const std::vector<double> expected2 = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0,
                                         0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(cells(row1), expected1);
  EXPECT_EQ(cells(row2), expected2);
}

// speed() and relativeSpeed(): |v| and |v - v_T|, against hand-computed norms.
TEST(FlightRecord, SpeedsAreTheNormsOfTheVelocities)
{
  vpFlightRecord r;
  r.v[0] = 1.0;
  r.v[1] = 2.0;
  r.v[2] = 2.0;
  r.targetVel[0] = 1.0;
  EXPECT_DOUBLE_EQ(r.speed(), 3.0);
  EXPECT_DOUBLE_EQ(r.relativeSpeed(), std::sqrt(8.0));
}
