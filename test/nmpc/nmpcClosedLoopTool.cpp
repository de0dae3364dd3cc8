// Development tool: run the model-only closed loop (stationary or moving) and print the metrics.
// Usage: nmpc-closed-loop [stationary|moving] [N] [ttc|distance|none] [actual|virtual|off] [key=value ...]
#include "nmpcClosedLoop.h"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char **argv)
{
  vpServoNMPCConfig cfg;
  nmpcLoopOptions opt;
  if (argc > 1 && std::string(argv[1]) == "moving") {
    opt.moving = true;
    opt.rStar = 3.0;
    opt.duration = 20.0;
    cfg.distanceMin = 3.0;
  }
  if (argc > 2)
    cfg.horizon = static_cast<unsigned>(std::atoi(argv[2]));
  if (argc > 3) {
    const std::string c = argv[3];
    cfg.constraint = c == "ttc"        ? vpServoNMPCConfig::CONSTRAINT_TTC
                     : c == "distance" ? vpServoNMPCConfig::CONSTRAINT_DISTANCE
                                       : vpServoNMPCConfig::CONSTRAINT_NONE;
  }
  if (argc > 4) {
    const std::string c = argv[4];
    cfg.visibility = c == "actual"    ? vpServoNMPCConfig::VISIBILITY_ACTUAL
                     : c == "virtual" ? vpServoNMPCConfig::VISIBILITY_VIRTUAL
                                      : vpServoNMPCConfig::VISIBILITY_OFF;
  }
  for (int i = 5; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    const std::string k = a.substr(0, eq);
    const double v = std::atof(a.substr(eq + 1).c_str());
    if (k == "pos")
      cfg.weightPosition = vpColVector(3, v);
    else if (k == "posz") // after pos=: the vertical weight alone (default 20)
      cfg.weightPosition[2] = v;
    else if (k == "tiltlimit")
      cfg.weightTiltLimit = v;
    else if (k == "tiltmax") // degrees
      cfg.tiltMax = vpMath::rad(v);
    else if (k == "vel")
      cfg.weightVelocity = vpColVector(3, v);
    else if (k == "tilt")
      cfg.weightTilt = v;
    else if (k == "perc")
      cfg.weightPerception = v;
    else if (k == "thrust")
      cfg.weightThrust = v;
    else if (k == "rates")
      cfg.weightRates = vpColVector(3, v);
    else if (k == "vis")
      cfg.weightVisibility = v;
    else if (k == "ttc")
      cfg.weightTtc = v;
    else if (k == "dist")
      cfg.weightDistance = v;
    else if (k == "term")
      cfg.terminalWeight = v;
    else if (k == "iters")
      cfg.maxIterations = static_cast<unsigned>(v);
    else if (k == "start")
      opt.startDistance = v;
    else if (k == "v0")
      opt.startSpeed = v;
    else if (k == "dur")
      opt.duration = v;
    else if (k == "tc")
      cfg.tcMin = v;
    else if (k == "ms") // 1: multiple shooting, 0: single shooting
      cfg.shooting = v > 0 ? vpServoNMPCConfig::SHOOTING_MULTIPLE : vpServoNMPCConfig::SHOOTING_SINGLE;
    else if (k == "cw")
      cfg.continuityWeight = v;
    else {
      std::cerr << "unknown key " << k << std::endl;
      return 1;
    }
  }
  vpServoNMPC task(cfg);
  const nmpcLoopResult r = nmpcRunClosedLoop(task, opt);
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
  if (std::getenv("NMPC_TRACE"))
    for (size_t i = 0; i < r.rangeHistory.size();
         i += (std::getenv("NMPC_EVERY") ? std::atoi(std::getenv("NMPC_EVERY")) : 5))
      std::cout << i * cfg.dt << " r=" << r.rangeHistory[i] << " pitch=" << r.pitchHistory[i]
                << " v=" << r.speedHistory[i] << " in=" << r.inBoundHistory[i] << " c=" << r.thrustHistory[i]
                << " it=" << r.iterations[i] << " ms=" << r.solveMs[i] << " ceres=" << r.ceresMs[i]
                << " pre=" << r.preMs[i] << " jac=" << r.jacMs[i] << " res=" << r.resMs[i] << " lin=" << r.linMs[i]
                << " cost=" << r.cost[i] << "\n";
  return 0;
}
