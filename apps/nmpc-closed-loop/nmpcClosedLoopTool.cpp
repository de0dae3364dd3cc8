// Development tool: run the model-only closed loop (stationary or moving) and print the metrics.
// Usage: nmpc-closed-loop [stationary|moving] [N] [ttc|distance|none] [actual|virtual|off] [key=value ...]
#include "nmpcClosedLoop.h"

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <visp3/common_app/vpProgramCli.h>

namespace {
// The key=value overrides, applied in the order given (posz after pos sets the vertical weight alone).
std::map<std::string, std::function<void(double, vpServoNMPCConfig &, nmpcLoopOptions &)>> overrides()
{
  using C = vpServoNMPCConfig;
  using O = nmpcLoopOptions;
  return {{"pos", [](double v, C &c, O &) { c.weightPosition = vpColVector(3, v); }},
          {"posz", [](double v, C &c, O &) { c.weightPosition[2] = v; }}, // after pos=: the vertical weight alone
          {"tiltlimit", [](double v, C &c, O &) { c.weightTiltLimit = v; }},
          {"tiltmax", [](double v, C &c, O &) { c.tiltMax = vpMath::rad(v); }}, // degrees
          {"vel", [](double v, C &c, O &) { c.weightVelocity = vpColVector(3, v); }},
          {"tilt", [](double v, C &c, O &) { c.weightTilt = v; }},
          {"perc", [](double v, C &c, O &) { c.weightPerception = v; }},
          {"thrust", [](double v, C &c, O &) { c.weightThrust = v; }},
          {"rates", [](double v, C &c, O &) { c.weightRates = vpColVector(3, v); }},
          {"vis", [](double v, C &c, O &) { c.weightVisibility = v; }},
          {"ttc", [](double v, C &c, O &) { c.weightTtc = v; }},
          {"dist", [](double v, C &c, O &) { c.weightDistance = v; }},
          {"term", [](double v, C &c, O &) { c.terminalWeight = v; }},
          {"iters", [](double v, C &c, O &) { c.maxIterations = static_cast<unsigned>(v); }},
          {"start", [](double v, C &, O &o) { o.startDistance = v; }},
          {"v0", [](double v, C &, O &o) { o.startSpeed = v; }},
          {"dur", [](double v, C &, O &o) { o.duration = v; }},
          {"tc", [](double v, C &c, O &) { c.tcMin = v; }},
          {"ceres", // 1: ceres::Solve() throughout, 0: the stage-wise solver
           [](double v, C &c, O &) { c.solver = v > 0 ? C::SOLVER_CERES : C::SOLVER_STRUCTURED; }}};
}
} // namespace

int main(int argc, char **argv)
{
  vpServoNMPCConfig cfg;
  nmpcLoopOptions opt;
  std::string scenario = "stationary", constraint, visibility;
  unsigned int horizon = cfg.horizon;
  std::vector<std::string> sets;
  const auto table = overrides();
  std::string keys;
  for (const auto &kv : table)
    keys += (keys.empty() ? "" : " ") + kv.first;

  CLI::App app{"Development tool: runs the model-only closed loop of vpServoNMPC (stationary or moving target) and "
               "prints the metrics. NMPC_TRACE=1 in the environment adds one line per NMPC_EVERY (default 5) steps.",
               "nmpc-closed-loop"};
  app.add_option("scenario", scenario, "stationary (default) or moving (r* = 3 m, 20 s, distance bound 3 m)")
      ->check(CLI::IsMember({"stationary", "moving"}).description(""))
      ->type_name("stationary|moving");
  vpAddIntegerOption(app, "horizon", horizon, 1, 500, "NMPC horizon N");
  app.add_option("constraint", constraint, "range constraint (default: vpServoNMPCConfig's)")
      ->check(CLI::IsMember({"ttc", "distance", "none"}).description(""))
      ->type_name("ttc|distance|none");
  app.add_option("visibility", visibility, "visibility term (default: vpServoNMPCConfig's)")
      ->check(CLI::IsMember({"actual", "virtual", "off"}).description(""))
      ->type_name("actual|virtual|off");
  app.add_option("overrides", sets, "weights and loop options, in order; keys: " + keys)
      ->type_name("key=value")
      ->check(CLI::Validator(
          [&table](std::string &kv) {
            const size_t eq = kv.find('=');
            if (eq == std::string::npos)
              return "expects key=value, got '" + kv + "'";
            if (!table.count(kv.substr(0, eq)))
              return "unknown key '" + kv.substr(0, eq) + "'";
            try {
              vpParseNumber(kv.substr(0, eq), kv.substr(eq + 1), -1e12, 1e12);
            } catch (const vpException &e) {
              return e.getStringMessage();
            }
            return std::string();
          },
          ""));
  if (const int rc = vpParseCommandLine(app, argc, argv); rc >= 0)
    return rc;
  size_t every = 5;
  if (const char *e = std::getenv("NMPC_EVERY")) {
    try {
      every = static_cast<size_t>(vpParseInteger("NMPC_EVERY", e, 1, 1000000));
    } catch (const vpException &ex) {
      return vpReportUsageError(app, ex.getStringMessage());
    }
  }

  if (scenario == "moving") {
    opt.moving = true;
    opt.rStar = 3.0;
    opt.duration = 20.0;
  }
  cfg.horizon = horizon;
  if (!constraint.empty())
    cfg.constraint = constraint == "ttc"        ? vpServoNMPCConfig::CONSTRAINT_TTC
                     : constraint == "distance" ? vpServoNMPCConfig::CONSTRAINT_DISTANCE
                                                : vpServoNMPCConfig::CONSTRAINT_NONE;
  if (!visibility.empty())
    cfg.visibility = visibility == "actual"    ? vpServoNMPCConfig::VISIBILITY_ACTUAL
                     : visibility == "virtual" ? vpServoNMPCConfig::VISIBILITY_VIRTUAL
                                               : vpServoNMPCConfig::VISIBILITY_OFF;
  for (const std::string &kv : sets) {
    const size_t eq = kv.find('=');
    table.at(kv.substr(0, eq))(vpParseNumber(kv.substr(0, eq), kv.substr(eq + 1), -1e12, 1e12), cfg, opt);
  }
  try {
    vpServoNMPC task(cfg);
    vpNMPCSolver::tuneProcessForRealTime(); // a development tool: one closed loop per process
    const nmpcLoopResult r = nmpcRunClosedLoop(task, opt);
    if (r.solveMs.empty())
      throw vpException(vpException::badValue, "the closed loop ran no step (dur=%g)", opt.duration);
    std::vector<double> t = r.solveMs;
    std::sort(t.begin(), t.end());
    const double med = t[t.size() / 2], p99 = t[std::min(t.size() - 1, static_cast<size_t>(0.99 * t.size()))];
    double it = 0;
    for (int i : r.iterations)
      it += i;
    std::cout << "max_pitch_deg " << r.maxPitchDeg << " max_roll_deg " << r.maxRollDeg << " max_speed " << r.maxSpeed
              << " overshoot " << r.overshoot << " min_range " << r.minRange << " in_bound " << r.inBoundFraction
              << " final_err " << r.finalRangeError << " nan " << r.nanCommands << " fallbacks " << r.fallbacks
              << "\nsolve_ms median " << med << " p99 " << p99 << " max " << t.back() << " mean_iters "
              << it / r.iterations.size() << std::endl;
    // The cost of each term of the optimal control problem in the plan of the last step (which penalty shaped it).
    const vpServoNMPCSummary &last = task.getLastSolveSummary();
    std::cout << "terms of the last solve (t = " << (r.rangeHistory.size() - 1) * cfg.dt << " s):";
    for (unsigned int i = 0; i < last.nbTerms; ++i)
      std::cout << " " << last.terms[i].name << "=" << last.terms[i].cost;
    std::cout << std::endl;
    if (std::getenv("NMPC_TRACE"))
      for (size_t i = 0; i < r.rangeHistory.size(); i += every)
        std::cout << i * cfg.dt << " r=" << r.rangeHistory[i] << " pitch=" << r.pitchHistory[i]
                  << " v=" << r.speedHistory[i] << " in=" << r.inBoundHistory[i] << " c=" << r.thrustHistory[i]
                  << " it=" << r.iterations[i] << " ms=" << r.solveMs[i] << " ceres=" << r.ceresMs[i]
                  << " pre=" << r.preMs[i] << " jac=" << r.jacMs[i] << " res=" << r.resMs[i] << " lin=" << r.linMs[i]
                  << " cost=" << r.cost[i] << "\n";
  } catch (const std::exception &e) {
    return vpReportRunError(e);
  }
  return vpExitSuccess;
}
