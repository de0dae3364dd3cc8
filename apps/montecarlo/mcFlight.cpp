/*
 * One randomised Monte-Carlo flight. GPL-2.0-or-later.
 */
#include "mcFlight.h"
#include <visp3/flight/vpQuadrotorControllerFactory.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpMath.h>
#include <visp3/quadrotor/vpFlightMetrics.h>
#include <visp3/quadrotor/vpQuadrotorIbvsController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>

namespace {
// SplitMix64 finaliser: decorrelates neighbouring (seed, index) pairs.
std::uint64_t mix(std::uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::string num(double v)
{
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

void configure(vpQuadrotorScenario &sc, const mcRunParameters &p)
{
  auto set = [&sc](const char *name, double v) { sc.set(name, num(v)); };
  set("start_x", sc.get("start_x") + p.startDx);
  set("start_y", sc.get("start_y") + p.startDy);
  set("start_z", sc.get("start_z") + p.startDz);
  set("start_yaw_deg", p.startYawDeg);
  set("start_vx", p.startVx);
  set("start_vy", p.startVy);
  set("start_vz", p.startVz);
  set("target_x", p.targetX);
  set("target_y", p.targetY);
  set("target_z", p.targetZ);
  if (p.scenario != "stationary") {
    set("target_speed", p.targetSpeed);
    set("target_amplitude", p.targetAmplitude);
    set("target_period", p.targetPeriod);
  }
  // The observation carries the target velocity (moving targets); each controller decides whether it uses it.
  set("share_target_velocity", p.shareTargetVelocity && p.scenario != "stationary" ? 1 : 0);
  set("pixel_noise", p.pixelNoise);
  set("range_noise", p.rangeNoise);
  set("dropout", p.dropout);
  set("dropout_burst", p.dropoutBurst);
  set("latency_steps", p.latencySteps);
  set("seed", p.cameraSeed);
  set("duration", p.duration);
  if (p.nmpcHorizon > 0)
    set("nmpc_horizon", p.nmpcHorizon);
  sc.set("nmpc_shooting", p.nmpcShooting);
  sc.validate();
}

std::unique_ptr<vpQuadrotorController> makeController(const std::string &name, const vpQuadrotorScenario &sc,
                                                      const mcRunParameters &p)
{
  vpQuadrotorControllerOptions o;
  // The baseline in its documented default configuration: it estimates the target motion from the image-error
  // drift and does not add the shared target velocity (adding it on top degrades it, see doc/robustness.md).
  o.ibvsUseSharedTargetVelocity = false;
  // A wall-time cap makes the plan depend on the machine load (and so on the number of worker threads).
  o.nmpcMaxSolveTime = p.nmpcTimeCap > 0 ? p.nmpcTimeCap : 1e3;
  return vpQuadrotorControllerFactory::create(name, sc, o);
}

// The scenario's closed loop (vpQuadrotorScenario::run) with the truth model perturbed: mass and drag scaled, the
// applied thrust is the command times thrustGain(). The controller is not told.
std::vector<vpFlightRecord> flyWithMismatch(vpQuadrotorScenario &sc, const mcRunParameters &p,
                                            vpQuadrotorController &controller, mcRunResult &res)
{
  vpQuadrotorParameters truth = sc.vehicleParameters();
  truth.mass *= p.massScale;
  truth.dragCoefficients *= p.dragScale;
  truth.thrustGain = p.thrustGain();
  sc.setVehicleParameters(truth);
  const std::vector<vpFlightRecord> log = sc.run(controller);
  for (const vpFlightRecord &r : log) {
    res.solveMs.push_back(r.solveMs);
    if (!r.solveOk)
      ++res.solveFailures;
    if (r.controllerThrew)
      ++res.controllerExceptions;
  }
  return log;
}
} // namespace

mcRunParameters mcRunParameters::sample(std::uint64_t seed, int index, double duration)
{
  std::mt19937_64 rng(mix(mix(seed) ^ static_cast<std::uint64_t>(index)));
  auto U = [&rng](double a, double b) { return a + (b - a) * std::generate_canonical<double, 53>(rng); };
  auto I = [&rng](int a, int b) { return a + static_cast<int>(rng() % static_cast<std::uint64_t>(b - a + 1)); };
  mcRunParameters p;
  p.index = index;
  static const char *const names[] = {"stationary", "moving", "gate"};
  p.scenario = names[I(0, 2)];
  const vpQuadrotorScenario def(p.scenario);
  p.cameraSeed = static_cast<unsigned int>(rng() % 1000000007ULL);
  p.startDx = U(-0.5, 0.5);
  p.startDy = U(-0.5, 0.5);
  p.startDz = U(-0.3, 0.3);
  p.startYawDeg = U(-10, 10);
  p.startVx = U(-0.5, 0.5);
  p.startVy = U(-0.5, 0.5);
  p.startVz = U(-0.3, 0.3);
  if (p.scenario == "stationary") {
    p.targetX = U(10, 20);
    p.targetY = U(-2, 2);
    p.targetZ = U(0.5, 2);
  } else if (p.scenario == "moving") {
    p.targetX = def.get("target_x");
    p.targetY = def.get("target_y");
    p.targetZ = def.get("target_z") + U(-0.3, 0.3);
    p.targetSpeed = U(2.5, 3.6);
    p.targetAmplitude = U(1.5, 3.0);
    p.targetPeriod = U(4.0, 6.0);
  } else {
    p.targetX = def.get("target_x") + U(-0.5, 0.5);
    p.targetY = def.get("target_y") + U(-0.3, 0.3);
    p.targetZ = def.get("target_z") + U(-0.3, 0.3);
    p.targetSpeed = U(1.0, 2.0);
    p.targetAmplitude = U(0.8, 1.5);
    p.targetPeriod = def.get("target_period");
  }
  p.pixelNoise = U(0, 2);
  p.rangeNoise = U(0, 0.1);
  p.dropout = U(0, 0.3);
  p.dropoutBurst = static_cast<unsigned int>(I(1, 10));
  p.latencySteps = static_cast<unsigned int>(I(0, 2));
  p.massScale = U(0.9, 1.1);
  p.thrustConstantScale = U(0.95, 1.05);
  p.dragScale = U(0.5, 2.0);
  p.duration = duration > 0 ? duration : def.get("duration");
  return p;
}

void mcRunParameters::removeDisturbances()
{
  pixelNoise = rangeNoise = dropout = 0.0;
  dropoutBurst = 1;
  latencySteps = 0;
  massScale = thrustConstantScale = dragScale = 1.0;
}

std::vector<std::string> mcRunParameters::csvColumns()
{
  return {"run",           "scenario",        "camera_seed",      "start_dx",      "start_dy",           "start_dz",
          "start_yaw_deg", "start_vx",        "start_vy",         "start_vz",      "target_x",           "target_y",
          "target_z",      "target_speed",    "target_amplitude", "target_period", "pixel_noise",        "range_noise",
          "dropout",       "dropout_burst_s", "latency_steps",    "mass_scale",    "thrust_const_scale", "drag_scale",
          "thrust_gain",   "duration"};
}

std::vector<std::string> mcRunParameters::csvValues() const
{
  return {std::to_string(index),
          scenario,
          std::to_string(cameraSeed),
          num(startDx),
          num(startDy),
          num(startDz),
          num(startYawDeg),
          num(startVx),
          num(startVy),
          num(startVz),
          num(targetX),
          num(targetY),
          num(targetZ),
          num(targetSpeed),
          num(targetAmplitude),
          num(targetPeriod),
          num(pixelNoise),
          num(rangeNoise),
          num(dropout),
          num(0.05 * dropoutBurst),
          std::to_string(latencySteps),
          num(massScale),
          num(thrustConstantScale),
          num(dragScale),
          num(thrustGain()),
          num(duration)};
}

bool mcRunResult::success() const
{
  return !crashed && visibleFraction >= 0.99 && rangeErrorMean <= 0.3;
}

bool mcRunResult::collision() const
{
  return !crashed && minRange < 0.3;
}

std::vector<std::string> mcRunResult::csvColumns()
{
  return {"crashed",
          "steps",
          "nan_commands",
          "controller_exceptions",
          "solve_failures",
          "visible_fraction",
          "in_bound_fraction",
          "final_range_error_m",
          "range_error_mean_m",
          "range_error_max_m",
          "image_error_rms_px",
          "min_range_m",
          "max_speed_mps",
          "max_roll_deg",
          "max_pitch_deg",
          "overshoot_m",
          "success",
          "collision",
          "solve_ms_max",
          "wall_s",
          "error"};
}

std::vector<std::string> mcRunResult::csvValues() const
{
  const double mx = solveMs.empty() ? 0.0 : *std::max_element(solveMs.begin(), solveMs.end());
  std::string e = error;
  std::replace(e.begin(), e.end(), ',', ';');
  std::replace(e.begin(), e.end(), '\n', ' ');
  return {crashed ? "1" : "0",
          std::to_string(steps),
          std::to_string(nanCommands),
          std::to_string(controllerExceptions),
          std::to_string(solveFailures),
          num(visibleFraction),
          num(inBoundFraction),
          num(finalRangeError),
          num(rangeErrorMean),
          num(rangeErrorMax),
          num(imageErrorRms),
          num(minRange),
          num(maxSpeed),
          num(maxRollDeg),
          num(maxPitchDeg),
          num(overshoot),
          success() ? "1" : "0",
          collision() ? "1" : "0",
          num(mx),
          num(wallSeconds),
          "\"" + e + "\""};
}

mcRunResult mcFly(const mcRunParameters &p, const std::string &controller)
{
  mcRunResult res;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    vpQuadrotorScenario sc(p.scenario);
    configure(sc, p);
    std::unique_ptr<vpQuadrotorController> ctrl = makeController(controller, sc, p);
    const std::vector<vpFlightRecord> log = flyWithMismatch(sc, p, *ctrl, res);
    const vpFlightMetrics m = sc.metrics(log);
    res.steps = static_cast<int>(log.size());
    res.nanCommands = m.nanCommands;
    res.visibleFraction = m.visibleFraction;
    res.inBoundFraction = m.inBoundFraction;
    res.finalRangeError = m.finalRangeError;
    res.rangeErrorMean = m.rangeErrorMean;
    res.rangeErrorMax = m.rangeErrorMax;
    res.imageErrorRms = m.imageErrorRms;
    res.minRange = m.minRange;
    res.maxSpeed = m.maxSpeed;
    res.maxRollDeg = m.maxRollDeg;
    res.maxPitchDeg = m.maxPitchDeg;
    res.overshoot = m.overshoot;
  } catch (const std::exception &e) {
    res.crashed = true;
    res.error = e.what();
  } catch (...) {
    res.crashed = true;
    res.error = "unknown exception";
  }
  res.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}
