#include <visp3/quadrotor/vpQuadrotorScenario.h>

#include <chrono>
#include <deque>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include <visp3/core/vpException.h>
#include <visp3/core/vpMath.h>
#include <visp3/quadrotor/vpQuadrotorSimulator.h>

namespace {
struct NumSpec
{
  const char *name;
  double lo, hi;
  bool loOpen; // value must be > lo rather than >= lo
  bool integer;
};

const double inf = std::numeric_limits<double>::infinity();

// Order here is the order of parameterNames() and of metrics.json.
const NumSpec kNum[] = {{"target_x", -inf, inf, false, false},
                        {"target_y", -inf, inf, false, false},
                        {"target_z", -inf, inf, false, false},
                        {"start_x", -inf, inf, false, false},
                        {"start_y", -inf, inf, false, false},
                        {"start_z", -inf, inf, false, false},
                        {"start_yaw_deg", -360, 360, false, false},
                        {"start_vx", -50, 50, false, false},
                        {"start_vy", -50, 50, false, false},
                        {"start_vz", -50, 50, false, false},
                        {"r_star", 0, inf, true, false},
                        {"tc_min", 0, inf, true, false},
                        {"target_speed", 0, 50, false, false},
                        {"target_amplitude", 0, inf, true, false},
                        {"target_period", 0, inf, true, false},
                        {"target_heading_deg", -360, 360, false, false},
                        {"target_ramp", 0, 3600, false, false},
                        {"fx", 0, inf, true, false},
                        {"fy", 0, inf, true, false},
                        {"u0", -inf, inf, false, false},
                        {"v0", -inf, inf, false, false},
                        {"image_w", 1, 100000, false, true},
                        {"image_h", 1, 100000, false, true},
                        {"bound_w", 0, inf, true, false},
                        {"bound_h", 0, inf, true, false},
                        {"camera_tilt_deg", -89, 89, false, false},
                        {"camera_x", -inf, inf, false, false},
                        {"pixel_noise", 0, inf, false, false},
                        {"range_noise", 0, 1, false, false},
                        {"dropout", 0, 0.99, false, false},
                        {"dropout_burst", 1, 100000, false, true},
                        {"latency_steps", 0, 1000, false, true},
                        {"seed", 0, 4294967295.0, false, true},
                        {"velocity_noise", 0, inf, false, false},
                        {"attitude_noise_deg", 0, 90, false, false},
                        {"duration", 0, 3600, true, false},
                        {"dt", 0, 1, true, false},
                        {"share_target_velocity", 0, 1, false, true},
                        {"ibvs_lambda0", 0, inf, true, false},
                        {"ibvs_lambda_inf", 0, inf, true, false},
                        {"ibvs_lambda_slope", 0, inf, true, false},
                        {"ibvs_ki", 0, inf, false, false},
                        {"ibvs_kv", 0, inf, true, false},
                        {"ibvs_katt", 0, inf, true, false},
                        {"ibvs_max_speed", 0, inf, true, false},
                        {"ibvs_max_tilt_deg", 0, 80, true, false},
                        {"ibvs_motion_comp", 0, 1, false, true},
                        {"nmpc_horizon", 1, 500, false, true},
                        {"nmpc_motion_comp", 0, 1, false, true},
                        {"nmpc_max_iterations", 1, 1000, false, true},
                        {"nmpc_visibility_weight", 0, inf, false, false},
                        {"nmpc_actuation_delay", 0, 1, false, false},
                        {"nmpc_disturbance_tau", 0, 100, false, false},
                        {"est_tau", 0, 100, true, false},
                        {"est_sigma_a", 0, 100, true, false},
                        {"est_sigma_a_quiet", 0, 100, false, false},
                        {"r_min", 0, inf, false, false},
                        {"rate_xy_max", 0, 100, true, false},
                        {"rate_z_max", 0, 100, true, false},
                        {"thrust_max", 0, 1000, true, false},
                        {"tag_size", 0, inf, true, false},
                        {"room_x_min", -inf, inf, false, false},
                        {"room_x_max", -inf, inf, false, false},
                        {"room_y_min", -inf, inf, false, false},
                        {"room_y_max", -inf, inf, false, false},
                        {"room_z_min", -inf, inf, false, false},
                        {"room_z_max", -inf, inf, false, false}};

struct ChoiceSpec
{
  const char *name;
  std::vector<std::string> values;
};
const ChoiceSpec kChoice[] = {{"constraint", {"ttc", "distance", "none"}},
                              {"visibility", {"actual", "virtual", "off"}},
                              {"nmpc_shooting", {"single", "multiple"}},
                              {"nmpc_solver", {"structured", "ceres"}},
                              {"nmpc_target_model", {"estimator", "lowpass"}},
                              {"tag_detection", {"roi", "full"}}};

const NumSpec *findNum(const std::string &name)
{
  for (const NumSpec &s : kNum)
    if (name == s.name)
      return &s;
  return nullptr;
}

const ChoiceSpec *findChoice(const std::string &name)
{
  for (const ChoiceSpec &s : kChoice)
    if (name == s.name)
      return &s;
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

vpColVector vec3(double a, double b, double c)
{
  vpColVector v(3);
  v[0] = a;
  v[1] = b;
  v[2] = c;
  return v;
}
} // namespace

vpQuadrotorScenario::vpQuadrotorScenario(const std::string &name) : m_name(name), m_num(), m_choice(), m_vehicle()
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Common defaults (doc/simulator.md): 752 x 480 camera with an 80 deg horizontal field of view (fx = fy = 448.1),
  // bound 557 x 336, 20 Hz, body rates within 3 rad/s (roll, pitch) and 1.5 rad/s (yaw), thrust within 20 m/s^2.
  m_num = {{"target_x", 20},
           {"target_y", 0},
           {"target_z", 1},
           {"start_x", 0},
           {"start_y", 0},
           {"start_z", 1},
           {"start_yaw_deg", 0},
           {"start_vx", 0},
           {"start_vy", 0},
           {"start_vz", 0},
           {"r_star", 2},
           {"tc_min", 2},
           {"target_speed", 0},
           {"target_amplitude", 3},
           {"target_period", 4},
           {"target_heading_deg", 0},
           {"target_ramp", 1},
           {"fx", 448.1},
           {"fy", 448.1},
           {"u0", nan},
           {"v0", nan},
           {"image_w", 752},
           {"image_h", 480},
           {"bound_w", 557},
           {"bound_h", 336},
           {"camera_tilt_deg", 0},
           {"camera_x", 0.1},
           {"pixel_noise", 0},
           {"range_noise", 0},
           {"dropout", 0},
           {"dropout_burst", 1},
           {"latency_steps", 0},
           {"seed", 1},
           {"velocity_noise", 0},
           {"attitude_noise_deg", 0},
           {"duration", 15},
           {"dt", 0.05},
           {"share_target_velocity", 0},
           {"ibvs_lambda0", nan},
           {"ibvs_lambda_inf", nan},
           {"ibvs_lambda_slope", nan},
           {"ibvs_ki", nan},
           {"ibvs_kv", nan},
           {"ibvs_katt", nan},
           {"ibvs_max_speed", nan},
           {"ibvs_max_tilt_deg", nan},
           {"ibvs_motion_comp", nan},
           {"nmpc_horizon", 20},
           {"nmpc_motion_comp", 1},
           {"nmpc_max_iterations", 10},
           {"nmpc_visibility_weight", nan},
           {"nmpc_actuation_delay", nan},
           {"nmpc_disturbance_tau", 1.0},
           {"est_tau", 1.0},
           {"est_sigma_a", 6.0},
           {"est_sigma_a_quiet", 2.0},
           {"r_min", 1.0},
           {"rate_xy_max", 3.0},
           {"rate_z_max", 1.5},
           {"thrust_max", 20.0},
           {"tag_size", 1.0},
           {"room_x_min", nan},
           {"room_x_max", nan},
           {"room_y_min", nan},
           {"room_y_max", nan},
           {"room_z_min", nan},
           {"room_z_max", nan}};
  m_choice = {{"constraint", "ttc"},
              {"visibility", "actual"},
              {"nmpc_shooting", "single"},
              {"nmpc_solver", "ceres"},
              {"nmpc_target_model", "estimator"},
              {"tag_detection", "roi"}};
  if (name == "stationary") {
    // defaults above
  } else if (name == "moving") {
    // S path from (3, 0, 1); the camera (0.1 m ahead of the body origin) starts exactly r* = 3 m behind.
    m_num["target_x"] = 3;
    m_num["start_x"] = -0.1;
    m_num["r_star"] = 3;
    m_num["target_speed"] = 3.6;
    m_num["target_amplitude"] = 3;
    m_num["target_period"] = 4;
    m_num["duration"] = 20;
  } else if (name == "gate") {
    m_num["target_x"] = 4;
    m_num["r_star"] = 2;
    m_num["target_speed"] = 2;
    m_num["target_amplitude"] = 1.5;
    m_num["duration"] = 20;
    m_num["tag_size"] = 0.5; // met at ~2 m: a smaller tag stays in the image
  } else if (name == "experiment") {
    // An indoor test: a 5 m x 4.3 m x 3 m room, a 0.75 m target moved back and forth by hand (here a sinusoid
    // across the line of sight, amplitude 1.5 m, peak 2 m/s: 2.7 m/s^2, what a 15 deg roll gives), the left imager
    // of a RealSense D435i at 1280 x 640 (fx = fy = 640 / tan(43.5 deg) = 674.4: the datasheet's 87 deg horizontal
    // field of view over 1280 px; 640 of its 720 rows), velocity from a tracking camera (0.03 m/s noise), bearing
    // and range from the detection (1 px, 2 %), one frame of latency.
    m_num["room_x_min"] = 0.0;
    m_num["room_x_max"] = 5.0;
    m_num["room_y_min"] = -2.15;
    m_num["room_y_max"] = 2.15;
    m_num["room_z_min"] = 0.0;
    m_num["room_z_max"] = 3.0;
    m_num["target_x"] = 3.2;
    m_num["target_z"] = 1.5;
    m_num["target_heading_deg"] = 90;
    m_num["start_x"] = 1.1;
    m_num["start_z"] = 1.5;
    m_num["r_star"] = 2;
    m_num["target_speed"] = 2;
    m_num["target_amplitude"] = 1.5;
    m_num["target_ramp"] = 3; // a hand starts gently: 3 s to full amplitude
    m_num["image_w"] = 1280;
    m_num["image_h"] = 640;
    m_num["fx"] = 674.4;
    m_num["fy"] = 674.4;
    m_num["bound_w"] = 948;
    m_num["bound_h"] = 448;
    m_num["pixel_noise"] = 1.0;
    m_num["range_noise"] = 0.02;
    m_num["latency_steps"] = 1;
    m_num["velocity_noise"] = 0.03;
    m_num["tag_size"] = 0.75;
    m_num["duration"] = 20;
  } else {
    throw vpException(vpException::badValue, "unknown scenario '%s' (expected stationary, moving, gate or experiment)",
                      name.c_str());
  }
}

std::vector<std::string> vpQuadrotorScenario::parameterNames()
{
  std::vector<std::string> n;
  for (const NumSpec &s : kNum)
    n.emplace_back(s.name);
  for (const ChoiceSpec &s : kChoice)
    n.emplace_back(s.name);
  return n;
}

void vpQuadrotorScenario::set(const std::string &name, const std::string &value)
{
  if (const ChoiceSpec *c = findChoice(name)) {
    for (const std::string &v : c->values) {
      if (v == value) {
        m_choice[name] = value;
        return;
      }
    }
    std::string allowed;
    for (const std::string &v : c->values)
      allowed += (allowed.empty() ? "" : "|") + v;
    throw vpException(vpException::badValue, "bad value '%s' for parameter '%s' (expected %s)", value.c_str(),
                      name.c_str(), allowed.c_str());
  }
  const NumSpec *s = findNum(name);
  if (!s)
    throw vpException(vpException::badValue, "unknown parameter '%s'", name.c_str());
  const char *begin = value.c_str();
  char *end = nullptr;
  const double x = std::strtod(begin, &end);
  if (value.empty() || end == begin || *end != '\0' || !std::isfinite(x))
    throw vpException(vpException::badValue, "bad value '%s' for parameter '%s' (not a finite number)", value.c_str(),
                      name.c_str());
  if ((s->loOpen ? !(x > s->lo) : !(x >= s->lo)) || !(x <= s->hi))
    throw vpException(vpException::badValue, "bad value '%s' for parameter '%s' (allowed %s%g, %g])", value.c_str(),
                      name.c_str(), s->loOpen ? "(" : "[", s->lo, s->hi);
  if (s->integer && x != std::floor(x))
    throw vpException(vpException::badValue, "bad value '%s' for parameter '%s' (must be an integer)", value.c_str(),
                      name.c_str());
  m_num[name] = x;
}

double vpQuadrotorScenario::get(const std::string &name) const
{
  auto it = m_num.find(name);
  if (it == m_num.end())
    throw vpException(vpException::badValue, "unknown numeric parameter '%s'", name.c_str());
  if (name == "u0" && std::isnan(it->second))
    return 0.5 * m_num.at("image_w");
  if (name == "v0" && std::isnan(it->second))
    return 0.5 * m_num.at("image_h");
  return it->second;
}

std::string vpQuadrotorScenario::getChoice(const std::string &name) const
{
  auto it = m_choice.find(name);
  if (it == m_choice.end())
    throw vpException(vpException::badValue, "unknown choice parameter '%s'", name.c_str());
  return it->second;
}

std::vector<std::pair<std::string, std::string>> vpQuadrotorScenario::effectiveParameters() const
{
  std::vector<std::pair<std::string, std::string>> p;
  const vpQuadrotorIbvsGains g = ibvsGains();
  const std::map<std::string, double> gains = {{"ibvs_lambda0", g.lambdaZero},
                                               {"ibvs_lambda_inf", g.lambdaInfinity},
                                               {"ibvs_lambda_slope", g.lambdaSlope},
                                               {"ibvs_ki", g.integralGain},
                                               {"ibvs_kv", g.velocityGain},
                                               {"ibvs_katt", g.attitudeGain},
                                               {"ibvs_max_speed", g.maxSpeed},
                                               {"ibvs_max_tilt_deg", g.maxTilt * 180.0 / M_PI},
                                               {"ibvs_motion_comp", g.compensateTargetMotion ? 1.0 : 0.0}};
  for (const NumSpec &s : kNum) {
    auto it = gains.find(s.name);
    p.emplace_back(s.name, fmt(it != gains.end() ? it->second : get(s.name)));
  }
  for (const ChoiceSpec &s : kChoice)
    p.emplace_back(s.name, getChoice(s.name));
  return p;
}

void vpQuadrotorScenario::validate() const
{
  if (get("bound_w") > get("image_w"))
    throw vpException(vpException::badValue, "bad value for parameter 'bound_w' (larger than image_w)");
  if (get("bound_h") > get("image_h"))
    throw vpException(vpException::badValue, "bad value for parameter 'bound_h' (larger than image_h)");
  if ((m_name == "gate" || m_name == "experiment") && get("target_amplitude") <= 0.0)
    throw vpException(vpException::badValue, "bad value for parameter 'target_amplitude'");
  if (getChoice("constraint") == "distance" && !(get("r_min") < get("r_star")))
    throw vpException(vpException::badValue,
                      "bad value %g for parameter 'r_min' (the safety distance must be below r_star = %g)",
                      get("r_min"), get("r_star"));
  const char *room[3][2] = {{"room_x_min", "room_x_max"}, {"room_y_min", "room_y_max"}, {"room_z_min", "room_z_max"}};
  for (const auto &axis : room)
    if (std::isnan(get(axis[0])) != std::isnan(get(axis[1])) || get(axis[0]) >= get(axis[1]))
      throw vpException(vpException::badValue, "bad values for parameters '%s' and '%s' (need both, min < max)",
                        axis[0], axis[1]);
  // Parameters without a finite table bound: beyond 1e6 the products of the simulation (positions, pixels,
  // ranges) overflow to inf and the run would log garbage as valid measurements.
  const double maxMagnitude = 1e6;
  for (const NumSpec &s : kNum) {
    if (std::isfinite(s.lo) && std::isfinite(s.hi))
      continue;
    const double x = get(s.name);
    if (std::isnan(x))
      continue; // not set: derived from other parameters (set() refuses non-finite values)
    if (!(std::fabs(x) <= maxMagnitude))
      throw vpException(vpException::badValue, "bad value %g for parameter '%s' (|value| must be <= %g)", x, s.name,
                        maxMagnitude);
  }
  // The step count is an int and the log holds every step: bound it before it overflows or exhausts memory.
  const double maxSteps = 1e7, steps = std::round(get("duration") / get("dt"));
  if (!(steps >= 1.0 && steps <= maxSteps))
    throw vpException(vpException::badValue,
                      "bad values for parameters 'duration' (%g) and 'dt' (%g): %g steps (allowed 1 to %g)",
                      get("duration"), get("dt"), steps, maxSteps);
}

vpCameraParameters vpQuadrotorScenario::cameraParameters() const
{
  return vpCameraParameters(get("fx"), get("fy"), get("u0"), get("v0"));
}

vpSimulatedCamera vpQuadrotorScenario::makeCamera() const
{
  vpSimulatedCamera cam(cameraParameters(), static_cast<unsigned int>(get("image_w")),
                        static_cast<unsigned int>(get("image_h")), vec3(get("camera_x"), 0.0, 0.0),
                        get("camera_tilt_deg"));
  cam.setPixelNoise(get("pixel_noise"));
  cam.setRangeNoise(get("range_noise"));
  cam.setDropout(get("dropout"), static_cast<unsigned int>(get("dropout_burst")));
  cam.setLatency(static_cast<unsigned int>(get("latency_steps")));
  cam.setSeed(static_cast<unsigned int>(get("seed")));
  return cam;
}

vpSimulatedTarget vpQuadrotorScenario::makeTarget() const
{
  const vpColVector p0 = vec3(get("target_x"), get("target_y"), get("target_z"));
  if (m_name == "moving")
    return vpSimulatedTarget::sPath(p0, get("target_speed"), get("target_amplitude"), get("target_period"),
                                    get("target_ramp"));
  if (m_name == "gate" || m_name == "experiment")
    return vpSimulatedTarget::gate(p0, get("target_amplitude"), get("target_speed"), get("target_ramp"),
                                   vpMath::rad(get("target_heading_deg")));
  return vpSimulatedTarget::stationary(p0);
}

vpQuadrotorState vpQuadrotorScenario::startState() const
{
  vpQuadrotorState x = vpQuadrotorState::atRest(get("start_x"), get("start_y"), get("start_z"),
                                                vpMath::rad(get("start_yaw_deg")), m_vehicle.gravity);
  x.v_W[0] = get("start_vx");
  x.v_W[1] = get("start_vy");
  x.v_W[2] = get("start_vz");
  return x;
}

vpQuadrotorIbvsGains vpQuadrotorScenario::ibvsGains() const
{
  vpQuadrotorIbvsGains g;
  auto over = [this](const char *name, double &dst, double scale = 1.0) {
    const double v = m_num.at(name);
    if (!std::isnan(v))
      dst = v * scale;
  };
  over("ibvs_lambda0", g.lambdaZero);
  over("ibvs_lambda_inf", g.lambdaInfinity);
  over("ibvs_lambda_slope", g.lambdaSlope);
  over("ibvs_ki", g.integralGain);
  over("ibvs_kv", g.velocityGain);
  over("ibvs_katt", g.attitudeGain);
  over("ibvs_max_speed", g.maxSpeed);
  over("ibvs_max_tilt_deg", g.maxTilt, M_PI / 180.0);
  g.maxRate = get("rate_xy_max");
  g.maxYawRate = get("rate_z_max");
  g.maxThrust = get("thrust_max");
  if (!std::isnan(m_num.at("ibvs_motion_comp")))
    g.compensateTargetMotion = m_num.at("ibvs_motion_comp") > 0.5;
  g.useTargetVelocity = get("share_target_velocity") > 0.5;
  g.gravity = m_vehicle.gravity;
  return g;
}

std::vector<vpFlightRecord> vpQuadrotorScenario::run(vpQuadrotorController &controller) const
{
  return run(controller, vpMeasurementSource());
}

std::vector<vpFlightRecord> vpQuadrotorScenario::run(vpQuadrotorController &controller,
                                                     const vpMeasurementSource &source) const
{
  validate();
  vpQuadrotorSimulator sim(m_vehicle);
  sim.setState(startState());
  vpSimulatedCamera camera = makeCamera();
  const vpSimulatedTarget target = makeTarget();
  controller.reset();

  // Separate generator for the state sensor so that it does not perturb the camera's random sequence.
  std::mt19937 rng(static_cast<unsigned int>(get("seed")) + 7919u);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double velNoise = get("velocity_noise"), attNoise = vpMath::rad(get("attitude_noise_deg"));
  const bool shareTargetVel = get("share_target_velocity") > 0.5;
  const double dt = get("dt");
  const int n = std::max(1, static_cast<int>(std::lround(get("duration") / dt)));
  const double g = m_vehicle.gravity;

  const size_t latency = static_cast<size_t>(get("latency_steps"));
  std::deque<vpCameraMeasurement> sourceDelay;
  std::vector<vpFlightRecord> log;
  log.reserve(static_cast<size_t>(n));
  vpQuadrotorObservation obs;
  vpColVector hover(4, 0.0);
  hover[0] = g;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const vpQuadrotorState x = sim.getState();
    const vpHomogeneousMatrix wMb = x.wMb();
    const vpColVector pT = target.position(t), vT = target.velocity(t);
    const vpCameraMeasurement truth = camera.project(wMb, pT);
    // A measurement source (image in the loop) is delayed by latency_steps like the simulated camera's own
    // measurements, so that the controller's latency model holds whichever source measures.
    vpCameraMeasurement meas;
    if (source) {
      sourceDelay.push_back(source(wMb, pT, t));
      if (sourceDelay.size() > latency) {
        meas = sourceDelay.front();
        sourceDelay.pop_front();
      } // else: nothing has arrived yet (meas.valid is false)
    } else {
      meas = camera.measure(wMb, pT);
    }

    obs.time = t;
    obs.measurementValid = meas.valid;
    if (meas.valid) {
      obs.u = meas.u;
      obs.v = meas.v;
      obs.bearing = meas.bearing;
      obs.range = meas.range;
    }
    for (unsigned int i = 0; i < 3; ++i)
      obs.v_W[i] = x.v_W[i] + velNoise * normal(rng);
    if (attNoise > 0.0) {
      const vpThetaUVector tu(attNoise * normal(rng), attNoise * normal(rng), attNoise * normal(rng));
      obs.q_WB = vpQuaternionVector(vpRotationMatrix(tu) * x.wRb());
    } else {
      obs.q_WB = x.q_WB;
    }
    obs.targetVelocityKnown = shareTargetVel;
    obs.targetVelocity_W = shareTargetVel ? vT : vpColVector(3, 0.0);

    vpColVector u;
    bool ok = true, threw = false;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      u = controller.computeCommand(obs, t);
      ok = controller.lastSolveOk();
    } catch (const vpException &) {
      u = hover;
      ok = false;
      threw = true;
    }
    const auto t1 = std::chrono::steady_clock::now();

    vpFlightRecord r;
    r.t = t;
    const vpColVector rpy = x.rollPitchYaw();
    for (unsigned int i = 0; i < 3; ++i) {
      r.p[i] = x.p_W[i];
      r.v[i] = x.v_W[i];
      r.rpy[i] = rpy[i];
      r.w[i] = x.w_B[i];
      r.target[i] = pT[i];
      r.targetVel[i] = vT[i];
    }
    r.q[0] = x.q_WB.x();
    r.q[1] = x.q_WB.y();
    r.q[2] = x.q_WB.z();
    r.q[3] = x.q_WB.w();
    r.thrust = x.thrust;
    r.trueInFront = truth.inFront;
    r.trueU = truth.u;
    r.trueV = truth.v;
    r.trueRange = truth.range;
    r.measValid = meas.valid;
    r.measU = meas.u;
    r.measV = meas.v;
    r.measRange = meas.range;
    bool finite = u.size() == 4;
    for (unsigned int i = 0; i < 4; ++i) {
      r.cmd[i] = (i < u.size()) ? u[i] : std::numeric_limits<double>::quiet_NaN();
      finite = finite && std::isfinite(r.cmd[i]);
    }
    r.solveMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
    r.solveOk = ok && finite;
    r.controllerThrew = threw;
    log.push_back(r);

    sim.step(finite ? u : hover, dt);
  }
  return log;
}

vpFlightMetrics vpQuadrotorScenario::metrics(const std::vector<vpFlightRecord> &log) const
{
  // The desired feature is on the optical axis: the principal point.
  const vpCameraParameters cam = cameraParameters();
  vpFlightMetrics m = vpFlightMetrics::compute(log, get("r_star"), get("image_w"), get("image_h"), get("bound_w"),
                                               get("bound_h"), cam.get_u0(), cam.get_v0());
  if (!std::isnan(get("room_x_min")))
    m.roomViolations = vpFlightMetrics::countRoomViolations(
        log, vec3(get("room_x_min"), get("room_y_min"), get("room_z_min")),
        vec3(get("room_x_max"), get("room_y_max"), get("room_z_max")));
  return m;
}
