/*
 * One randomised Monte-Carlo flight. GPL-2.0-or-later.
 */
#include "mcFlight.h"
#include <visp3/common_app/vpFlightParameters.h>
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
#include <cstdlib>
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

//! \e v rounded to the 10 significant digits runs.csv records (num()): a run replays from its CSV row.
double recorded(double v)
{
  return std::strtod(num(v).c_str(), nullptr);
}

void configure(vpQuadrotorScenarioOptions &o, const mcRunParameters &p)
{
  vpQuadrotorSimulationOptions &s = o.simulation;
  vpCameraSensorModelOptions &c = o.camera;
  vpSimulatedTargetOptions &t = o.target;
  s.startX = recorded(s.startX + p.startDx);
  s.startY = recorded(s.startY + p.startDy);
  s.startZ = recorded(s.startZ + p.startDz);
  s.startYawDeg = recorded(p.startYawDeg);
  s.startVx = recorded(p.startVx);
  s.startVy = recorded(p.startVy);
  s.startVz = recorded(p.startVz);
  t.x = recorded(p.targetX);
  t.y = recorded(p.targetY);
  t.z = recorded(p.targetZ);
  if (p.scenario != "stationary") {
    t.speed = recorded(p.targetSpeed);
    t.amplitude = recorded(p.targetAmplitude);
    t.period = recorded(p.targetPeriod);
  }
  // The observation carries the target velocity (moving targets); each controller decides whether it uses it.
  s.shareTargetVelocity = p.shareTargetVelocity && p.scenario != "stationary";
  c.pixelNoise = recorded(p.pixelNoise);
  c.rangeNoise = recorded(p.rangeNoise);
  c.dropout = recorded(p.dropout);
  c.dropoutBurst = p.dropoutBurst;
  c.latencySteps = p.latencySteps;
  s.seed = p.cameraSeed;
  s.duration = recorded(p.duration);
  o.validate();
}

std::unique_ptr<vpQuadrotorController> makeController(const std::string &name, const vpQuadrotorScenario &sc,
                                                      vpQuadrotorControllerOptions o)
{
  // The baseline in its documented default configuration: it estimates the target motion from the image-error
  // drift and does not add the shared target velocity (adding it on top degrades it, see doc/robustness.md).
  o.ibvsUseSharedTargetVelocity = false;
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
    if (!r.measValid)
      ++res.stepsWithoutMeasurement;
    else if (!r.solveOk)
      ++res.solveFailures;
    if (r.solverFallback)
      ++res.solverFallbacks;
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
  const vpQuadrotorScenarioOptions def = vpQuadrotorScenarioOptions::preset(p.scenario);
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
    p.targetX = def.target.x;
    p.targetY = def.target.y;
    p.targetZ = def.target.z + U(-0.3, 0.3);
    p.targetSpeed = U(2.5, 3.6);
    p.targetAmplitude = U(1.5, 3.0);
    p.targetPeriod = U(4.0, 6.0);
  } else {
    p.targetX = def.target.x + U(-0.5, 0.5);
    p.targetY = def.target.y + U(-0.3, 0.3);
    p.targetZ = def.target.z + U(-0.3, 0.3);
    p.targetSpeed = U(1.0, 2.0);
    p.targetAmplitude = U(0.8, 1.5);
    p.targetPeriod = def.target.period;
  }
  p.pixelNoise = U(0, 2);
  p.rangeNoise = U(0, 0.1);
  p.dropout = U(0, 0.3);
  p.dropoutBurst = static_cast<unsigned int>(I(1, 10));
  p.latencySteps = static_cast<unsigned int>(I(0, 2));
  p.massScale = U(0.9, 1.1);
  p.thrustConstantScale = U(0.95, 1.05);
  p.dragScale = U(0.5, 2.0);
  p.duration = duration > 0 ? duration : def.simulation.duration;
  return p;
}

std::vector<mcEnvelopeCell> mcEnvelopeCells()
{
  std::vector<mcEnvelopeCell> cells;
  for (const char *scenario : {"gate", "moving"})
    for (double a : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0})
      for (double noise : {0.0, 0.04, 0.08})
        cells.push_back({scenario, a, noise});
  return cells;
}

mcRunParameters mcRunParameters::sampleEnvelope(std::uint64_t seed, int index, double duration)
{
  mcRunParameters p = sample(seed, index, duration);
  static const std::vector<mcEnvelopeCell> cells = mcEnvelopeCells();
  const mcEnvelopeCell &cell = cells[static_cast<size_t>(index) % cells.size()];
  // Its own generator: the envelope's draws do not shift the campaign's.
  std::mt19937_64 rng(mix(mix(seed ^ 0x656e76656c6f7065ULL) ^ static_cast<std::uint64_t>(index)));
  auto U = [&rng](double a, double b) { return a + (b - a) * std::generate_canonical<double, 53>(rng); };
  const vpQuadrotorScenarioOptions def = vpQuadrotorScenarioOptions::preset(cell.scenario);
  p.scenario = cell.scenario;
  if (cell.scenario == "gate") {
    p.targetX = def.target.x + U(-0.5, 0.5);
    p.targetY = def.target.y + U(-0.3, 0.3);
    p.targetZ = def.target.z + U(-0.3, 0.3);
    p.targetAmplitude = U(0.8, 1.5);
    p.targetSpeed = std::sqrt(cell.acceleration * p.targetAmplitude);
    p.targetPeriod = def.target.period;
  } else {
    p.targetX = def.target.x;
    p.targetY = def.target.y;
    p.targetZ = def.target.z + U(-0.3, 0.3);
    p.targetSpeed = U(2.5, 3.6);
    p.targetAmplitude = U(1.5, 3.0);
    p.targetPeriod = 2.0 * M_PI * std::sqrt(p.targetAmplitude / cell.acceleration);
  }
  p.rangeNoise = cell.rangeNoise;
  p.duration = duration > 0 ? duration : def.simulation.duration;
  return p;
}

void mcRunParameters::removeDisturbances()
{
  keepDisturbances("none");
}

namespace {
// The entries of a comma-separated disturbance class list, each checked.
std::vector<std::string> disturbanceClasses(const std::string &classes)
{
  std::vector<std::string> out;
  std::stringstream in(classes);
  std::string name;
  while (std::getline(in, name, ','))
    out.push_back(name);
  if (out.empty())
    throw vpException(vpException::badValue, "disturbance classes: empty list (expected all, none or a comma-separated "
                                             "subset of noise, dropout, latency, mismatch)");
  for (const std::string &c : out)
    if (c != "noise" && c != "dropout" && c != "latency" && c != "mismatch" &&
        !(out.size() == 1 && (c == "all" || c == "none")))
      throw vpException(vpException::badValue,
                        "disturbance classes: unknown or misplaced entry '%s' (expected all, none or a comma-separated "
                        "subset of noise, dropout, latency, mismatch)",
                        c.c_str());
  return out;
}
} // namespace

void mcRunParameters::checkDisturbanceClasses(const std::string &classes)
{
  disturbanceClasses(classes);
}

void mcRunParameters::keepDisturbances(const std::string &classes)
{
  const std::vector<std::string> keep = disturbanceClasses(classes);
  if (keep.front() == "all")
    return;
  auto kept = [&keep](const char *c) { return std::find(keep.begin(), keep.end(), c) != keep.end(); };
  if (!kept("noise"))
    pixelNoise = rangeNoise = 0.0;
  if (!kept("dropout")) {
    dropout = 0.0;
    dropoutBurst = 1;
  }
  if (!kept("latency"))
    latencySteps = 0;
  if (!kept("mismatch"))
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
  return !crashed && metrics.visibleFraction >= 0.99 && metrics.rangeErrorMean <= 0.3;
}

bool mcRunResult::collision() const
{
  return !crashed && metrics.minRange < 0.3;
}

std::vector<std::string> mcRunResult::csvColumns()
{
  return {"crashed",
          "steps",
          "nan_commands",
          "controller_exceptions",
          "solve_failures",
          "steps_without_measurement",
          "solver_fallbacks",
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
          std::to_string(metrics.nanCommands),
          std::to_string(controllerExceptions),
          std::to_string(solveFailures),
          std::to_string(stepsWithoutMeasurement),
          std::to_string(solverFallbacks),
          num(metrics.visibleFraction),
          num(metrics.inBoundFraction),
          num(metrics.finalRangeError),
          num(metrics.rangeErrorMean),
          num(metrics.rangeErrorMax),
          num(metrics.imageErrorRms),
          num(metrics.minRange),
          num(metrics.maxSpeed),
          num(metrics.maxRollDeg),
          num(metrics.maxPitchDeg),
          num(metrics.overshoot),
          success() ? "1" : "0",
          collision() ? "1" : "0",
          num(mx),
          num(wallSeconds),
          "\"" + e + "\""};
}

void mcApplyCampaignDefaults(vpFlightConfiguration &c)
{
  c.controllers.nmpc.task.maxSolveTime = 1e3;
}

mcRunResult mcFly(const mcRunParameters &p, const std::string &controller)
{
  mcRunResult res;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    vpFlightConfiguration c = vpFlightConfiguration::preset(p.scenario);
    mcApplyCampaignDefaults(c);
    for (const std::string &kv : p.sets)
      vpFlightParameters::set(c, kv);
    configure(c.scenario, p);
    c.validate();
    vpQuadrotorScenario sc(c.scenario);
    std::unique_ptr<vpQuadrotorController> ctrl = makeController(controller, sc, c.controllers);
    const std::vector<vpFlightRecord> log = flyWithMismatch(sc, p, *ctrl, res);
    res.metrics = sc.metrics(log);
    res.steps = static_cast<int>(log.size());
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
