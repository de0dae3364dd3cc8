#include <visp3/quadrotor/vpFlightMetrics.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <visp3/core/vpException.h>

#include <nlohmann/json.hpp>

namespace {
// Nearest-rank percentile (p in (0, 100]) of a non-empty sample.
double percentile(std::vector<double> x, double p)
{
  std::sort(x.begin(), x.end());
  const size_t n = x.size();
  size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * n));
  rank = std::max<size_t>(1, std::min(n, rank));
  return x[rank - 1];
}

double median(std::vector<double> x)
{
  std::sort(x.begin(), x.end());
  const size_t n = x.size();
  return (n % 2) ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

// The value the 10-significant-digit text of v denotes (an integer when that text is one); null if not finite.
nlohmann::ordered_json num(double v)
{
  if (!std::isfinite(v))
    return nullptr;
  std::ostringstream os;
  os.precision(10);
  os << v;
  const std::string t = os.str();
  if (t.find_first_not_of("-0123456789") == std::string::npos)
    return std::strtoll(t.c_str(), nullptr, 10);
  return std::strtod(t.c_str(), nullptr);
}
} // namespace

vpFlightMetrics vpFlightMetrics::compute(const std::vector<vpFlightRecord> &log, double rStar, double width,
                                         double height, double boundW, double boundH, double desiredU, double desiredV)
{
  if (log.empty())
    throw vpException(vpException::badValue, "vpFlightMetrics: empty log");
  if (!(rStar > 0.0) || !(width > 0.0) || !(height > 0.0) || !(boundW > 0.0) || !(boundH > 0.0))
    throw vpException(vpException::badValue, "vpFlightMetrics: r*, image and bound sizes must be > 0");

  const double uMin = 0.5 * (width - boundW), uMax = 0.5 * (width + boundW);
  const double vMin = 0.5 * (height - boundH), vMax = 0.5 * (height + boundH);
  vpFlightMetrics m;
  m.minRange = log.front().trueRange;
  size_t visible = 0, inBound = 0;
  std::vector<double> solve;
  solve.reserve(log.size());
  const double rad2deg = 180.0 / M_PI;
  for (const vpFlightRecord &r : log) {
    if (r.trueInFront && r.trueU >= 0.0 && r.trueU <= width && r.trueV >= 0.0 && r.trueV <= height)
      ++visible;
    if (r.trueInFront && r.trueU >= uMin && r.trueU <= uMax && r.trueV >= vMin && r.trueV <= vMax)
      ++inBound;
    m.maxSpeed = std::max(m.maxSpeed, r.speed());
    m.maxRollDeg = std::max(m.maxRollDeg, std::fabs(r.rpy[0]) * rad2deg);
    m.maxPitchDeg = std::max(m.maxPitchDeg, std::fabs(r.rpy[1]) * rad2deg);
    m.overshoot = std::max(m.overshoot, rStar - r.trueRange);
    m.minRange = std::min(m.minRange, r.trueRange);
    if (!std::isfinite(r.cmd[0]) || !std::isfinite(r.cmd[1]) || !std::isfinite(r.cmd[2]) || !std::isfinite(r.cmd[3]))
      ++m.nanCommands;
    if (r.solverFallback)
      ++m.solverFallbacks;
    solve.push_back(r.solveMs);
  }
  const double n = static_cast<double>(log.size());
  m.visibleFraction = visible / n;
  m.inBoundFraction = inBound / n;

  const double tEnd = log.back().t;
  double sum = 0.0;
  size_t cnt = 0;
  for (const vpFlightRecord &r : log) {
    if (r.t >= tEnd - 1.0 - 1e-9) {
      sum += std::fabs(r.trueRange - rStar);
      ++cnt;
    }
  }
  m.finalRangeError = sum / cnt;

  // Tracking over the second half of the flight.
  const double uStar = std::isfinite(desiredU) ? desiredU : 0.5 * width;
  const double vStar = std::isfinite(desiredV) ? desiredV : 0.5 * height;
  const double tHalf = log.front().t + 0.5 * (tEnd - log.front().t);
  double rangeSum = 0.0, pixSq = 0.0;
  size_t nHalf = 0, nFront = 0;
  for (const vpFlightRecord &r : log) {
    if (r.t < tHalf - 1e-9)
      continue;
    const double e = std::fabs(r.trueRange - rStar);
    rangeSum += e;
    m.rangeErrorMax = std::max(m.rangeErrorMax, e);
    ++nHalf;
    if (r.trueInFront) {
      pixSq += (r.trueU - uStar) * (r.trueU - uStar) + (r.trueV - vStar) * (r.trueV - vStar);
      ++nFront;
    }
  }
  m.rangeErrorMean = rangeSum / static_cast<double>(nHalf);
  m.imageErrorRms = nFront > 0 ? std::sqrt(pixSq / static_cast<double>(nFront)) : std::nan("");

  // Settle time: scan backwards for the start of the final run of steps satisfying both conditions.
  m.settleTime = -1.0;
  for (size_t i = log.size(); i-- > 0;) {
    const vpFlightRecord &r = log[i];
    if (std::fabs(r.trueRange - rStar) < 0.1 && r.relativeSpeed() < 0.2)
      m.settleTime = r.t;
    else
      break;
  }
  // Terminal stage: the braking of the approach, from the step of the highest speed to the settle time (or the end).
  size_t first = 0;
  for (size_t i = 1; i < log.size(); ++i)
    if (log[i].speed() > log[first].speed())
      first = i;
  const double tBrakeEnd = m.settleTime >= 0.0 ? m.settleTime : log.back().t;
  std::vector<double> pitch;
  for (size_t i = first; i < log.size() && log[i].t <= tBrakeEnd + 1e-9; ++i)
    pitch.push_back(log[i].rpy[1] * rad2deg);
  for (size_t i = 1; i < pitch.size(); ++i)
    m.terminalPitchVariationDeg += std::fabs(pitch[i] - pitch[i - 1]);
  // Monotone runs between turning points, with a 0.5 deg hysteresis: a run ends where the pitch has moved back by
  // more than 0.5 deg from the run's extreme.
  const double hysteresis = 0.5;
  std::vector<double> runs;
  if (!pitch.empty()) {
    double start = pitch[0], extreme = pitch[0];
    int dir = 0;
    for (size_t i = 1; i < pitch.size(); ++i) {
      const double x = pitch[i];
      if (dir == 0) {
        if (std::fabs(x - start) > hysteresis) {
          dir = x > start ? 1 : -1;
          extreme = x;
        }
      } else if ((x - extreme) * dir > 0) {
        extreme = x;
      } else if ((extreme - x) * dir > hysteresis) {
        runs.push_back(std::fabs(extreme - start));
        start = extreme;
        extreme = x;
        dir = -dir;
      }
    }
    if (dir != 0)
      runs.push_back(std::fabs(extreme - start));
  }
  // An oscillation swings back and forth: the smallest of three consecutive runs. A brake and a return to level (two
  // runs) is none; an overshoot of the level counts as its size.
  for (size_t i = 2; i < runs.size(); ++i)
    m.terminalPitchOscillationDeg =
        std::max(m.terminalPitchOscillationDeg, std::min(runs[i - 2], std::min(runs[i - 1], runs[i])));

  m.solveMsMedian = median(solve);
  m.solveMsP99 = percentile(solve, 99.0);
  return m;
}

int vpFlightMetrics::countRoomViolations(const std::vector<vpFlightRecord> &log, const vpColVector &lo,
                                         const vpColVector &hi)
{
  if (lo.size() != 3 || hi.size() != 3 || !(lo[0] < hi[0]) || !(lo[1] < hi[1]) || !(lo[2] < hi[2]))
    throw vpException(vpException::badValue, "vpFlightMetrics: the room corners must be 3-vectors with lo < hi");
  int n = 0;
  for (const vpFlightRecord &r : log) {
    bool inside = true;
    for (unsigned int i = 0; i < 3; ++i)
      inside = inside && r.p[i] >= lo[i] && r.p[i] <= hi[i];
    n += inside ? 0 : 1;
  }
  return n;
}

std::string vpFlightMetrics::toJson() const
{
  nlohmann::ordered_json j;
  j["visible_fraction"] = num(visibleFraction);
  j["in_bound_fraction"] = num(inBoundFraction);
  j["max_speed_mps"] = num(maxSpeed);
  j["max_roll_deg"] = num(maxRollDeg);
  j["max_pitch_deg"] = num(maxPitchDeg);
  j["overshoot_m"] = num(overshoot);
  j["final_range_error_m"] = num(finalRangeError);
  j["settle_time_s"] = settleTime < 0.0 ? nlohmann::ordered_json(nullptr) : num(settleTime);
  j["min_range_m"] = num(minRange);
  j["nan_commands"] = nanCommands;
  j["solver_fallbacks"] = solverFallbacks;
  j["solve_ms_median"] = num(solveMsMedian);
  j["solve_ms_p99"] = num(solveMsP99);
  j["range_error_mean_m"] = num(rangeErrorMean);
  j["range_error_max_m"] = num(rangeErrorMax);
  j["image_error_rms_px"] = num(imageErrorRms);
  j["terminal_pitch_variation_deg"] = num(terminalPitchVariationDeg);
  j["terminal_pitch_oscillation_deg"] = num(terminalPitchOscillationDeg);
  j["room_violations"] = roomViolations;
  return j.dump(2) + "\n";
}
