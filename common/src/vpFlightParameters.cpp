/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/common_app/vpInputFile.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>

#include <visp3/core/vpException.h>

namespace {
using Cfg = vpFlightConfiguration;

//! Bound of the fields without a physical one (the options' validate() use the same).
const double M = 1e6;

struct Entry
{
  const char *name;
  // numeric parameters
  double lo = 0, hi = 0;
  bool loOpen = false, integer = false;
  std::function<void(Cfg &, double)> setNum;
  std::function<double(const Cfg &)> getNum; //!< effective value; NaN: unset ("null")
  // choice parameters
  std::vector<std::pair<std::string, int>> choices;
  std::function<void(Cfg &, int)> setChoice;
  std::function<int(const Cfg &)> getChoice;
  const char *help = "";
  bool isChoice() const { return !choices.empty(); }
};

void assign(double &dst, double v)
{
  dst = v;
}
void assign(std::optional<double> &dst, double v)
{
  dst = v;
}
void assign(unsigned int &dst, double v)
{
  dst = static_cast<unsigned int>(v);
}
void assign(bool &dst, double v)
{
  dst = v > 0.5;
}
double value(double x)
{
  return x;
}
double value(const std::optional<double> &x)
{
  return x ? *x : std::numeric_limits<double>::quiet_NaN();
}
double value(unsigned int x)
{
  return x;
}
double value(bool x)
{
  return x ? 1.0 : 0.0;
}
template <class T> constexpr bool isInteger()
{
  return std::is_same<T, unsigned int>::value || std::is_same<T, bool>::value;
}

//! A numeric parameter with its own conversion (units, derived defaults).
Entry custom(const char *name, std::function<void(Cfg &, double)> set, std::function<double(const Cfg &)> get,
             double lo, double hi, bool loOpen, bool integer, const char *help)
{
  return Entry{name, lo, hi, loOpen, integer, std::move(set), std::move(get), {}, {}, {}, help};
}

//! A numeric parameter bound to the field \e f returns (a lambda Cfg & -> T &).
template <class F> Entry num(const char *name, F f, double lo, double hi, bool loOpen, const char *help)
{
  using T = std::remove_reference_t<decltype(f(std::declval<Cfg &>()))>;
  return custom(
      name, [f](Cfg &c, double v) { assign(f(c), v); }, [f](const Cfg &c) { return value(f(const_cast<Cfg &>(c))); },
      lo, hi, loOpen, isInteger<T>(), help);
}

//! An angle parameter in degrees bound to the field \e f returns in radians, in (lo, hi] [deg].
template <class F> Entry degrees(const char *name, F f, double lo, double hi, const char *help)
{
  return custom(
      name, [f](Cfg &c, double v) { f(c) = v * (M_PI / 180.0); },
      [f](const Cfg &c) { return f(const_cast<Cfg &>(c)) * 180.0 / M_PI; }, lo, hi, true, false, help);
}

//! A choice parameter bound to the enum field \e f returns.
template <class F>
Entry choice(const char *name, F f, std::vector<std::pair<std::string, int>> choices, const char *help)
{
  using T = std::remove_reference_t<decltype(f(std::declval<Cfg &>()))>;
  Entry e;
  e.name = name;
  e.choices = std::move(choices);
  e.setChoice = [f](Cfg &c, int v) { f(c) = static_cast<T>(v); };
  e.getChoice = [f](const Cfg &c) { return static_cast<int>(f(const_cast<Cfg &>(c))); };
  e.help = help;
  return e;
}

#define FIELD(path)                                                                                                    \
  [](Cfg & c) -> auto &                                                                                                \
  {                                                                                                                    \
    return c.path;                                                                                                     \
  }

// The parameters, one line each, in the order of metrics.json (numeric ones first, then the choices).
const std::vector<Entry> &table()
{
  using N = vpServoNMPCConfig;
  static const std::vector<Entry> t = {
      num("target_x", FIELD(scenario.target.x), -M, M, false, "target start / centre x [m]"),
      num("target_y", FIELD(scenario.target.y), -M, M, false, "target start / centre y [m]"),
      num("target_z", FIELD(scenario.target.z), -M, M, false, "target start / centre z [m]"),
      num("start_x", FIELD(scenario.simulation.startX), -M, M, false, "vehicle start x [m]"),
      num("start_y", FIELD(scenario.simulation.startY), -M, M, false, "vehicle start y [m]"),
      num("start_z", FIELD(scenario.simulation.startZ), -M, M, false, "vehicle start z [m]"),
      num("start_yaw_deg", FIELD(scenario.simulation.startYawDeg), -360, 360, false, "vehicle start yaw [deg]"),
      num("start_vx", FIELD(scenario.simulation.startVx), -50, 50, false, "vehicle start velocity x [m/s]"),
      num("start_vy", FIELD(scenario.simulation.startVy), -50, 50, false, "vehicle start velocity y [m/s]"),
      num("start_vz", FIELD(scenario.simulation.startVz), -50, 50, false, "vehicle start velocity z [m/s]"),
      num("r_star", FIELD(scenario.simulation.rStar), 0, 1e5, true, "desired camera-to-target range [m]"),
      num("tc_min", FIELD(controllers.nmpc.task.tcMin), 0, M, true, "NMPC minimum time to collision [s]"),
      num("target_speed", FIELD(scenario.target.speed), 0, 50, false, "S path forward speed / gate peak speed [m/s]"),
      num("target_amplitude", FIELD(scenario.target.amplitude), 0, M, true, "S path / gate amplitude [m]"),
      num("target_period", FIELD(scenario.target.period), 0, M, true, "S path period [s]"),
      num("target_heading_deg", FIELD(scenario.target.headingDeg), -360, 360, false,
          "direction of the gate's oscillation [deg], 0 = along x"),
      num("target_ramp", FIELD(scenario.target.ramp), 0, 3600, false, "seconds to reach the full target speed"),
      num("fx", FIELD(scenario.camera.fx), 0, M, true,
          "focal length along u [px]; with image_w a field of view in [1, 170] deg"),
      num("fy", FIELD(scenario.camera.fy), 0, M, true,
          "focal length along v [px]; with image_h a field of view in [1, 170] deg"),
      custom(
          "u0", [](Cfg &c, double v) { c.scenario.camera.u0 = v; },
          [](const Cfg &c) { return c.scenario.camera.principalU(); }, -M, M, false, false,
          "principal point u [px] (default: image centre)"),
      custom(
          "v0", [](Cfg &c, double v) { c.scenario.camera.v0 = v; },
          [](const Cfg &c) { return c.scenario.camera.principalV(); }, -M, M, false, false,
          "principal point v [px] (default: image centre)"),
      num("image_w", FIELD(scenario.camera.imageWidth), 1, 100000, false, "image width [px]"),
      num("image_h", FIELD(scenario.camera.imageHeight), 1, 100000, false, "image height [px]"),
      num("bound_w", FIELD(scenario.camera.boundWidth), 0, M, true, "centred image bound width [px], <= image_w"),
      num("bound_h", FIELD(scenario.camera.boundHeight), 0, M, true, "centred image bound height [px], <= image_h"),
      num("camera_tilt_deg", FIELD(scenario.camera.tiltDeg), -89, 89, false, "camera tilt (up > 0) [deg]"),
      num("camera_x", FIELD(scenario.camera.offsetX), -10, 10, false, "camera position on the body x axis [m]"),
      num("pixel_noise", FIELD(scenario.camera.pixelNoise), 0, M, false, "pixel noise std [px]"),
      num("range_noise", FIELD(scenario.camera.rangeNoise), 0, 1, false, "relative range noise std"),
      num("dropout", FIELD(scenario.camera.dropout), 0, 0.99, false, "fraction of lost measurements"),
      num("dropout_burst", FIELD(scenario.camera.dropoutBurst), 1, 100000, false, "mean dropout burst [steps]"),
      num("latency_steps", FIELD(scenario.camera.latencySteps), 0, 1000, false, "measurement latency [steps]"),
      num("seed", FIELD(scenario.simulation.seed), 0, 4294967295.0, false, "seed of the sensor noise"),
      num("velocity_noise", FIELD(scenario.simulation.velocityNoise), 0, M, false,
          "measured vehicle velocity noise std [m/s]"),
      num("attitude_noise_deg", FIELD(scenario.simulation.attitudeNoiseDeg), 0, 90, false,
          "measured attitude noise std [deg]"),
      num("duration", FIELD(scenario.simulation.duration), 0, 3600, true, "flight duration [s]"),
      num("dt", FIELD(scenario.simulation.dt), 0, 1, true, "control period [s]"),
      num("share_target_velocity", FIELD(scenario.simulation.shareTargetVelocity), 0, 1, false,
          "1: the observation carries the true target velocity"),
      num("ibvs_lambda0", FIELD(controllers.ibvs.lambdaZero), 0, M, true, "IBVS gain at zero error [1/s]"),
      num("ibvs_lambda_inf", FIELD(controllers.ibvs.lambdaInfinity), 0, M, true, "IBVS gain at large error [1/s]"),
      num("ibvs_lambda_slope", FIELD(controllers.ibvs.lambdaSlope), 0, M, true, "IBVS adaptive-gain slope"),
      num("ibvs_ki", FIELD(controllers.ibvs.integralGain), 0, M, false, "IBVS integral gain [1/s^2]"),
      num("ibvs_kv", FIELD(controllers.ibvs.velocityGain), 0, M, true, "IBVS velocity gain [1/s]"),
      num("ibvs_katt", FIELD(controllers.ibvs.attitudeGain), 0, M, true, "IBVS attitude gain [1/s]"),
      num("ibvs_max_speed", FIELD(controllers.ibvs.maxSpeed), 0, M, true, "IBVS velocity reference limit [m/s]"),
      degrees("ibvs_max_tilt_deg", FIELD(controllers.ibvs.maxTilt), 0, 80, "IBVS tilt limit [deg]"),
      num("ibvs_motion_comp", FIELD(controllers.ibvs.compensateTargetMotion), 0, 1, false,
          "1: IBVS compensates the target motion (error drift)"),
      num("ibvs_est_lambda0", FIELD(controllers.ibvsEst.lambdaZero), 0, M, true, "ibvs-est gain at zero error [1/s]"),
      num("ibvs_est_lambda_inf", FIELD(controllers.ibvsEst.lambdaInfinity), 0, M, true,
          "ibvs-est gain at large error [1/s]"),
      num("ibvs_est_lambda_slope", FIELD(controllers.ibvsEst.lambdaSlope), 0, M, true, "ibvs-est adaptive-gain slope"),
      num("ibvs_est_kv", FIELD(controllers.ibvsEst.velocityGain), 0, M, true, "ibvs-est velocity gain [1/s]"),
      num("ibvs_est_max_speed", FIELD(controllers.ibvsEst.maxSpeed), 0, 100, true,
          "ibvs-est servo velocity reference limit [m/s]"),
      degrees("ibvs_est_max_tilt_deg", FIELD(controllers.ibvsEst.maxTilt), 0, 80, "ibvs-est tilt limit [deg]"),
      num("ibvs_est_hold", FIELD(controllers.ibvsEst.holdTimeout), 0, 100, false,
          "ibvs-est: follows the estimate this long after the last measurement [s], then brakes"),
      num("ibvs_est_max_vstd", FIELD(controllers.ibvsEst.maxVelocityStd), 0, 100, true,
          "ibvs-est feeds the estimate forward once its velocity std is at most this [m/s]"),
      num("follow_kp", FIELD(controllers.follow.positionGain), 0, M, true, "follow position gain [1/s]"),
      num("follow_max_speed", FIELD(controllers.follow.maxApproachSpeed), 0, 100, true,
          "follow approach speed limit [m/s]"),
      num("follow_kv", FIELD(controllers.follow.velocityGain), 0, M, true, "follow velocity gain [1/s]"),
      num("follow_ka", FIELD(controllers.follow.accelerationFeedForward), 0, 1, false,
          "follow: fraction of the target acceleration fed forward"),
      degrees("follow_max_tilt_deg", FIELD(controllers.follow.maxTilt), 0, 80, "follow tilt limit [deg]"),
      num("follow_katt", FIELD(controllers.follow.attitudeGain), 0, M, true, "follow attitude gain [1/s]"),
      num("follow_kyaw", FIELD(controllers.follow.yawGain), 0, M, true, "follow yaw gain towards the target [1/s]"),
      num("follow_hold", FIELD(controllers.follow.holdTimeout), 0, 100, false,
          "follow: follows the estimate this long after the last measurement [s], then brakes"),
      num("follow_max_vstd", FIELD(controllers.follow.maxVelocityStd), 0, 100, true,
          "follow uses the target's velocity once its std is at most this [m/s]"),
      num("nmpc_horizon", FIELD(controllers.nmpc.task.horizon), 1, 500, false, "NMPC horizon [steps]"),
      num("nmpc_max_iterations", FIELD(controllers.nmpc.task.maxIterations), 1, 1000, false,
          "NMPC solver iterations per solve"),
      num("nmpc_visibility_weight", FIELD(controllers.nmpc.task.weightVisibility), 0, M, false,
          "NMPC visibility penalty weight"),
      num("nmpc_safety_weight", FIELD(controllers.nmpc.task.weightSafetyDistance), 0, 1e12, false,
          "NMPC safety-distance penalty weight (0: off)"),
      num("nmpc_actuation_delay", FIELD(controllers.nmpcActuationDelay), 0, 1, false,
          "NMPC actuation delay [s], <= dt (default: min(dt, 1/K_p) of the vehicle's rate loop)"),
      num("nmpc_disturbance_tau", FIELD(controllers.nmpc.task.disturbanceTimeConstant), 0, 100, false,
          "NMPC offset-free disturbance estimate time constant [s] (0: off)"),
      num("nmpc_time_cap", FIELD(controllers.nmpc.task.maxSolveTime), 0, 1000, true,
          "NMPC wall-time cap per solve [s] (large: flights independent of the machine load)"),
      num("est_tau", FIELD(controllers.nmpc.estimator.tau), 0, 100, true, "estimator Singer time constant [s]"),
      num("est_sigma_a", FIELD(controllers.nmpc.estimator.sigmaAcceleration), 0, 100, true, "estimator manoeuvre std"),
      num("est_sigma_a_quiet", FIELD(controllers.nmpc.estimator.sigmaAccelerationQuiet), 0, 100, false,
          "estimator quiet-model acceleration std [m/s^2]"),
      num("est_adaptive", FIELD(controllers.nmpc.estimator.adaptiveFrequency), 0, 1, false,
          "1: the harmonic models follow the target's frequency (0: they stay at their frequencies)"),
      num("est_freq_window", FIELD(controllers.nmpc.estimator.frequencyWindow), 0, 600, true,
          "estimator window of the frequency fit [s]"),
      num("est_max_vstd", FIELD(controllers.nmpc.maxPredictionVelocityStd), 0, 100, true,
          "NMPC uses the target prediction once the estimator's velocity std is at most this [m/s]"),
      num("nmpc_standoff_k", FIELD(controllers.nmpc.standoffConfidence), 0, 100, false,
          "NMPC standoff confidence factor on the estimate's line-of-sight std (0: the standoff is r*)"),
      num("nmpc_standoff_t", FIELD(controllers.nmpc.standoffLookahead), 0, 100, false,
          "NMPC standoff lookahead on the estimate's line-of-sight velocity std [s]"),
      num("est_rest", FIELD(controllers.nmpc.estimator.restModel), 0, 1, false,
          "1: the estimator adds a rest model (target at rest or drifting slowly)"),
      num("est_sigma_rest", FIELD(controllers.nmpc.estimator.sigmaDriftRest), 0, 100, false,
          "estimator rest-model position random walk [m/sqrt(s)]"),
      num("est_rest_entry", FIELD(controllers.nmpc.estimator.restEntryRate), 0, 100, false,
          "estimator rate of the switch into the rest model [1/s]"),
      num("est_sigma_jh", FIELD(controllers.nmpc.estimator.sigmaJerkHarmonic), 0, 100, false,
          "estimator harmonic models' jerk noise [m/s^3]"),
      num("est_sigma_jp", FIELD(controllers.nmpc.estimator.sigmaJerkPeriodic), 0, 100, false,
          "estimator periodic model's jerk noise [m/s^3] (est_adaptive)"),
      choice("est_model", FIELD(controllers.nmpc.estimator.motionModel),
             {{"harmonic", vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC},
              {"jerk", vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_JERK}},
             "estimator manoeuvring models: harmonic or Singer jerk"),
      num("r_min", FIELD(controllers.nmpc.task.distanceMin), 0, M, false,
          "safety distance of constraint=distance [m], < r_star"),
      num("rate_xy_max", FIELD(scenario.simulation.rateXYMax), 0, 100, true, "roll/pitch rate limit [rad/s]"),
      num("rate_z_max", FIELD(scenario.simulation.rateZMax), 0, 100, true, "yaw rate limit [rad/s]"),
      num("thrust_max", FIELD(scenario.simulation.thrustMax), 0, 1000, true, "thrust limit [m/s^2]"),
      num("tag_size", FIELD(scenario.camera.tagSize), 1e-4, 1e4, false, "AprilTag side of --target apriltag [m]"),
      num("room_x_min", FIELD(scenario.simulation.roomXMin), -M, M, false, "room wall [m] (default: no room)"),
      num("room_x_max", FIELD(scenario.simulation.roomXMax), -M, M, false, "room wall [m]"),
      num("room_y_min", FIELD(scenario.simulation.roomYMin), -M, M, false, "room wall [m]"),
      num("room_y_max", FIELD(scenario.simulation.roomYMax), -M, M, false, "room wall [m]"),
      num("room_z_min", FIELD(scenario.simulation.roomZMin), -M, M, false, "room wall [m]"),
      num("room_z_max", FIELD(scenario.simulation.roomZMax), -M, M, false, "room wall [m]"),
      choice("constraint", FIELD(controllers.nmpc.task.constraint),
             {{"ttc", N::CONSTRAINT_TTC}, {"distance", N::CONSTRAINT_DISTANCE}, {"none", N::CONSTRAINT_NONE}},
             "NMPC range constraint"),
      choice("visibility", FIELD(controllers.nmpc.task.visibility),
             {{"actual", N::VISIBILITY_ACTUAL}, {"virtual", N::VISIBILITY_VIRTUAL}, {"off", N::VISIBILITY_OFF}},
             "NMPC visibility constraint"),
      choice("nmpc_solver", FIELD(controllers.nmpc.task.solver),
             {{"structured", N::SOLVER_STRUCTURED}, {"ceres", N::SOLVER_CERES}},
             "NMPC solver: stage-wise (ceres::Solve() as its fallback) or ceres::Solve() throughout"),
      choice("tag_detection", FIELD(scenario.camera.tagDetection),
             {{"roi", vpCameraSensorModelOptions::TAG_DETECTION_ROI},
              {"full", vpCameraSensorModelOptions::TAG_DETECTION_FULL}},
             "AprilTag detection of --target apriltag")};
  return t;
}
#undef FIELD

const Entry *find(const std::string &name)
{
  for (const Entry &e : table())
    if (name == e.name)
      return &e;
  return nullptr;
}

std::string fmt(double v)
{
  if (std::isnan(v))
    return "null"; // an unset optional parameter (the room of a scenario without one)
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

std::string choicesText(const Entry &e)
{
  std::string allowed;
  for (const auto &c : e.choices)
    allowed += (allowed.empty() ? "" : "|") + c.first;
  return allowed;
}

std::string rangeText(const Entry &e)
{
  std::ostringstream os;
  os.precision(12);
  os << (e.loOpen ? "(" : "[") << e.lo << ", " << e.hi << "]" << (e.integer ? " integer" : "");
  return os.str();
}
} // namespace

vpFlightConfiguration vpFlightConfiguration::preset(const std::string &scenarioName)
{
  vpFlightConfiguration c;
  c.scenario = vpQuadrotorScenarioOptions::preset(scenarioName);
  return c;
}

void vpFlightConfiguration::validate() const
{
  scenario.validate();
  controllers.validate(vpQuadrotorScenario(scenario));
}

std::vector<std::string> vpFlightParameters::names()
{
  std::vector<std::string> n;
  for (const Entry &e : table())
    n.emplace_back(e.name);
  return n;
}

bool vpFlightParameters::isChoice(const std::string &name)
{
  const Entry *e = find(name);
  return e && e->isChoice();
}

void vpFlightParameters::set(vpFlightConfiguration &c, const std::string &name, const std::string &value)
{
  const Entry *e = find(name);
  if (!e)
    throw vpException(vpException::badValue, "unknown parameter '%s'", name.c_str());
  if (e->isChoice()) {
    for (const auto &ch : e->choices) {
      if (ch.first == value) {
        e->setChoice(c, ch.second);
        return;
      }
    }
    throw vpException(vpException::badValue, "bad value '%s' for parameter '%s' (expected %s)", value.c_str(),
                      name.c_str(), choicesText(*e).c_str());
  }
  double x = NAN;
  if (!vpStrictNumber(value, x) || !std::isfinite(x)) // the one strict number of every program
    throw vpException(vpException::badValue, "bad value '%s' for parameter '%s' (not a finite number)", value.c_str(),
                      name.c_str());
  if ((e->loOpen ? !(x > e->lo) : !(x >= e->lo)) || !(x <= e->hi))
    throw vpException(vpException::badValue, "bad value '%s' for parameter '%s' (allowed %s%.15g, %.15g])",
                      value.c_str(), name.c_str(), e->loOpen ? "(" : "[", e->lo, e->hi);
  if (e->integer && x != std::floor(x))
    throw vpException(vpException::badValue, "bad value '%s' for parameter '%s' (must be an integer)", value.c_str(),
                      name.c_str());
  e->setNum(c, x);
}

void vpFlightParameters::set(vpFlightConfiguration &c, const std::string &nameValue)
{
  const size_t eq = nameValue.find('=');
  if (eq == std::string::npos || eq == 0)
    throw vpException(vpException::badValue, "expects name=value, got '%s'", nameValue.c_str());
  set(c, nameValue.substr(0, eq), nameValue.substr(eq + 1));
}

std::string vpFlightParameters::get(const vpFlightConfiguration &c, const std::string &name)
{
  const Entry *e = find(name);
  if (!e)
    throw vpException(vpException::badValue, "unknown parameter '%s'", name.c_str());
  if (e->isChoice()) {
    const int v = e->getChoice(c);
    for (const auto &ch : e->choices)
      if (ch.second == v)
        return ch.first;
    throw vpException(vpException::badValue, "parameter '%s' holds no valid choice (%d)", name.c_str(), v);
  }
  return fmt(e->getNum(c));
}

std::vector<std::pair<std::string, std::string>> vpFlightParameters::effective(const vpFlightConfiguration &c)
{
  std::vector<std::pair<std::string, std::string>> p;
  for (const Entry &e : table())
    p.emplace_back(e.name, get(c, e.name));
  return p;
}

std::string vpFlightParameters::help(const vpFlightConfiguration &c)
{
  std::ostringstream os;
  for (const Entry &e : table()) {
    os << "  " << e.name << "=" << get(c, e.name) << "  " << (e.isChoice() ? choicesText(e) : rangeText(e)) << "  "
       << e.help << "\n";
  }
  return os.str();
}
