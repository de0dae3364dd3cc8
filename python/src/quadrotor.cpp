/*
 * vispnmpc Python module: the quadrotor simulator (vpQuadrotorSimulator), the scenarios (vpQuadrotorScenario with the
 * --set parameters of vpFlightParameters) and the scenario runner (run_scenario: the metrics of the program
 * tutorial-nmpc-quadrotor and the flight log, point or AprilTag target). GPL-2.0-or-later.
 */
#include "bind.h"

#include <cstring>
#include <memory>

#include <visp3/common_app/vpFlightMetricsJson.h>
#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/flight/vpAprilTagMeasurementSource.h>
#include <visp3/flight/vpQuadrotorControllerFactory.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/quadrotor/vpCameraSensorModel.h>
#include <visp3/quadrotor/vpFlightMetrics.h>
#include <visp3/quadrotor/vpQuadrotorParameters.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>
#include <visp3/quadrotor/vpQuadrotorSimulator.h>
#include <visp3/quadrotor/vpQuadrotorState.h>
#include <visp3/quadrotor/vpSimulatedTarget.h>

namespace vispnmpc_py {
namespace {
// A --set value as the runner's command line would spell it.
std::string setText(const py::handle &value)
{
  if (py::isinstance<py::bool_>(value))
    return value.cast<bool>() ? "1" : "0";
  if (py::isinstance<py::str>(value))
    return value.cast<std::string>();
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value))
    return std::string(py::str(py::repr(value)));
  throw py::type_error("sets: the value of a parameter must be a number, a bool or a string, got " +
                       std::string(py::str(py::type::of(value).attr("__name__"))));
}

// The scenario's preset with the parameters of \e sets ({name: value}), validated.
vpFlightConfiguration configuration(const std::string &name, const py::object &sets)
{
  vpFlightConfiguration c = vpFlightConfiguration::preset(name);
  if (!sets.is_none()) {
    if (!py::isinstance<py::dict>(sets))
      throw py::type_error("sets: expected a dict {name: value}");
    for (const auto &kv : sets.cast<py::dict>()) {
      if (!py::isinstance<py::str>(kv.first))
        throw py::type_error("sets: parameter names must be strings");
      vpFlightParameters::set(c, kv.first.cast<std::string>(), setText(kv.second));
    }
  }
  c.validate();
  return c;
}

// The flight log as a structured array: the columns of log.csv (vpFlightRecord::csvColumns()), then
// solver_fallback and controller_threw; every field float64 (flags 0 / 1).
py::array flightLog(const std::vector<vpFlightRecord> &log)
{
  std::vector<std::string> cols = vpFlightRecord::csvColumns();
  cols.emplace_back("solver_fallback");
  cols.emplace_back("controller_threw");
  py::list fields;
  for (const std::string &c : cols)
    fields.append(py::make_tuple(c, "f8"));
  const py::dtype dt = py::module_::import("numpy").attr("dtype")(fields);
  py::array out(dt, std::vector<py::ssize_t>{static_cast<py::ssize_t>(log.size())});
  double *row = static_cast<double *>(out.mutable_data());
  for (const vpFlightRecord &r : log) {
    std::vector<double> v = {r.t};
    v.insert(v.end(), r.p, r.p + 3);
    v.insert(v.end(), r.v, r.v + 3);
    v.insert(v.end(), r.q, r.q + 4);
    v.insert(v.end(), r.rpy, r.rpy + 3);
    v.insert(v.end(), r.w, r.w + 3);
    v.push_back(r.thrust);
    v.insert(v.end(), r.target, r.target + 3);
    v.insert(v.end(), r.targetVel, r.targetVel + 3);
    v.insert(v.end(), {r.trueInFront ? 1.0 : 0.0, r.trueU, r.trueV, r.trueRange});
    v.insert(v.end(), {r.measValid ? 1.0 : 0.0, r.measU, r.measV, r.measRange});
    v.insert(v.end(), r.cmd, r.cmd + 4);
    v.insert(v.end(), {r.solveMs, r.solveOk ? 1.0 : 0.0, r.solverFallback ? 1.0 : 0.0, r.controllerThrew ? 1.0 : 0.0});
    std::memcpy(row, v.data(), sizeof(double) * cols.size());
    row += cols.size();
  }
  return out;
}

//! A scenario with its --set configuration: what a Python loop needs to fly it step by step.
struct Scenario
{
  vpFlightConfiguration config;
  std::unique_ptr<vpQuadrotorScenario> sc;
  vpSimulatedTarget target;
  Scenario(const std::string &name, const py::object &sets) : config(configuration(name, sets))
  {
    sc = std::make_unique<vpQuadrotorScenario>(config.scenario);
    target = sc->makeTarget();
  }
  py::tuple run(const std::string &controller, const std::string &targetName)
  {
    if (targetName != "point" && targetName != "apriltag")
      throw py::value_error("target: expected \"point\" or \"apriltag\", got \"" + targetName + "\"");
    std::unique_ptr<vpQuadrotorController> c =
        vpQuadrotorControllerFactory::create(controller, *sc, config.controllers);
    vpAprilTagDetectionStats tag;
    const bool apriltag = targetName == "apriltag";
    const std::vector<vpFlightRecord> log =
        withoutGil([&] { return apriltag ? sc->run(*c, vpMakeAprilTagSource(*sc, tag)) : sc->run(*c); });
    if (log.empty())
      throw py::value_error("the flight has no step: no result to report");
    const std::string metrics =
        vpFlightMetricsJson(config, *sc, c->name(), sc->metrics(log), apriltag ? &tag : nullptr);
    return py::make_tuple(py::module_::import("json").attr("loads")(metrics), flightLog(log));
  }
};

py::dict measurementDict(const vpCameraMeasurement &x)
{
  py::dict d;
  d["valid"] = x.valid;
  d["in_front"] = x.inFront;
  d["in_image"] = x.inImage;
  d["dropped"] = x.dropped;
  d["u"] = x.u;
  d["v"] = x.v;
  d["bearing"] = toNumpy(x.bearing);
  d["range"] = x.range;
  d["step_index"] = x.stepIndex;
  return d;
}

// The binding (camera, wMb, p_W) -> measurement dict of a member f of the camera (measure(), project()): the pose
// wMb (4, 4) and the target p_W (3, world) checked first.
template <class F> auto measurementOf(F f)
{
  return [f](vpCameraSensorModel &c, const py::object &wMb, const py::object &p) {
    return measurementDict((c.*f)(toHomogeneous(wMb, "wMb"), toColVector(p, "p_W", 3)));
  };
}

// The binding (scenario) -> what a member f of its vpQuadrotorScenario returns.
template <class R> auto scenarioOf(R (vpQuadrotorScenario::*f)() const)
{
  return [f](const Scenario &s) { return (s.sc.get()->*f)(); };
}

// The binding (scenario, t) -> numpy array of a member f of its target at time t (position(), velocity()).
auto targetOf(vpColVector (vpSimulatedTarget::*f)(double) const)
{
  return [f](const Scenario &s, double t) { return toNumpy((s.target.*f)(t)); };
}

void bindVehicle(py::module_ &m)
{
  using P = vpQuadrotorParameters;
  py::class_<P> p = configClass<P>(m, "QuadrotorParameters",
                                   "Physical values of the simulated quadrotor and its body-rate controller "
                                   "(vpQuadrotorParameters).");
  fields(p, {
                {"mass", &P::mass, "Mass, kg"},
                {"gravity", &P::gravity, "Gravity, m/s^2"},
                {"thrustMin", &P::thrustMin, "Mass-normalised thrust minimum, m/s^2"},
                {"thrustMax", &P::thrustMax, "Mass-normalised thrust maximum, m/s^2"},
                {"thrustTimeConstant", &P::thrustTimeConstant, "Thrust lag, s"},
                {"torqueTimeConstant", &P::torqueTimeConstant, "Motor lag, s"},
                {"innerRate", &P::innerRate, "Inner loop rate, Hz"},
                {"thrustGain", &P::thrustGain, "Actuator gain mismatch"},
                {"inertia", &P::inertia, 3, "Principal moments, kg m^2"},
                {"rateMax", &P::rateMax, 3, "Body-rate command saturation, rad/s"},
                {"torqueMax", &P::torqueMax, 3, "Torque saturation, N m"},
                {"rateKp", &P::rateKp, 3, "Body-rate P gains, 1/s"},
                {"rateKi", &P::rateKi, 3, "Body-rate I gains"},
                {"rateKd", &P::rateKd, 3, "Body-rate D gains"},
                {"dragCoefficients", &P::dragCoefficients, 3, "Linear drag, body axes, 1/s"},
            });

  using S = vpQuadrotorState;
  py::class_<S> s(m, "QuadrotorState", "Truth state of the simulated quadrotor (vpQuadrotorState).");
  s.def(py::init<>(), "At rest at the origin, level, hover thrust.")
      .def_static("at_rest", &S::atRest, py::arg("x"), py::arg("y"), py::arg("z"), py::arg("yaw"),
                  py::arg("gravity") = vpStandardGravity, "At rest, level, at (x, y, z) with the given yaw (rad).")
      .def_property_readonly("wMb", numpyOf(&S::wMb), "Pose of the body in the world (4, 4).")
      .def_property_readonly("roll_pitch_yaw", numpyOf(&S::rollPitchYaw), "ZYX angles (3), rad.");
  fields(s, {
                {"p_W", &S::p_W, 3, "Position of the body origin, world, m"},
                {"v_W", &S::v_W, 3, "Velocity, world, m/s"},
                {"q_WB", &S::q_WB, "Attitude (x, y, z, w)"},
                {"w_B", &S::w_B, 3, "Body rates, rad/s"},
                {"thrust", &S::thrust, "Actual mass-normalised thrust, m/s^2"},
                {"torque_B", &S::torque_B, 3, "Actual body torque, N m"},
            });

  using Q = vpQuadrotorSimulator;
  py::class_<Q>(m, "QuadrotorSimulator",
                "Rigid-body quadrotor truth model on thrust and body-rate commands, with the body-rate PID, actuator "
                "lags, saturations and drag (vpQuadrotorSimulator).")
      .def(py::init<const P &>(), py::arg("params") = P(), "Simulator with the vehicle parameters.")
      .def("set_state", &Q::setState, py::arg("state"), "Set the full state (resets the PID and the time).")
      .def_property_readonly("state", &Q::getState, "A copy of the truth state.")
      .def(
          "step",
          [](Q &q, const py::object &u, double dt) {
            const vpColVector c = toColVector(u, "u", 4);
            withoutGil([&] { q.step(c, dt); });
          },
          py::arg("u"), py::arg("dt"), "Hold u = [c, wx, wy, wz] for dt seconds.")
      .def_property_readonly("time", &Q::getTime, "Simulated time since set_state(), s.")
      .def_property_readonly("parameters", &Q::getParameters, py::return_value_policy::copy, "The parameters.");
}
} // namespace

void bindQuadrotor(py::module_ &m)
{
  bindVehicle(m);

  py::class_<vpCameraSensorModel>(m, "CameraSensor",
                                  "The scenario's point camera (vpCameraSensorModel): projection of the target, with "
                                  "its noise, dropout and latency.")
      .def("measure", measurementOf(&vpCameraSensorModel::measure), py::arg("wMb"), py::arg("p_W"),
           "Measurement of the target p_W (3, world) from the body pose wMb (4, 4), once per control step: dict of "
           "valid, in_front, in_image, dropped, u, v, bearing, range, step_index (the step it was taken).")
      .def("project", measurementOf(&vpCameraSensorModel::project), py::arg("wMb"), py::arg("p_W"),
           "Noise-free projection (same dict as measure()).")
      .def_property_readonly("camera_parameters", &vpCameraSensorModel::getCameraParameters,
                             py::return_value_policy::copy, "Intrinsics.")
      .def_property_readonly("width", &vpCameraSensorModel::getWidth, "Image width, px.")
      .def_property_readonly("height", &vpCameraSensorModel::getHeight, "Image height, px.")
      .def_property_readonly("bMc", numpyOf(&vpCameraSensorModel::get_bMc), "Camera pose in the body (4, 4).")
      .def_property_readonly("latency", &vpCameraSensorModel::getLatency, "Latency, control steps.");

  py::class_<Scenario>(
      m, "Scenario",
      "A flight scenario (\"stationary\", \"moving\", \"gate\", \"experiment\") with the parameters of "
      "the scenario runner's --set given as a dict {name: value} (vpFlightParameters). run() flies "
      "it; the other members let a Python loop fly it step by step.")
      .def(py::init<const std::string &, const py::object &>(), py::arg("name"), py::arg("sets") = py::none(),
           "The preset name with the parameters sets (ValueError naming a bad one).")
      .def("run", &Scenario::run, py::arg("controller") = "nmpc", py::arg("target") = "point",
           "Fly it with the controller \"nmpc\" or \"ibvs\" against the target \"point\" or \"apriltag\" (the GIL "
           "released): (metrics dict, flight log).")
      .def_property_readonly("name", scenarioOf(&vpQuadrotorScenario::getName), "Scenario name.")
      .def_property_readonly("dt", scenarioOf(&vpQuadrotorScenario::dt), "Control period, s.")
      .def_property_readonly("r_star", scenarioOf(&vpQuadrotorScenario::rStar), "Desired range, m.")
      .def_property_readonly(
          "duration", [](const Scenario &s) { return s.sc->options().simulation.duration; }, "Flight duration, s.")
      .def_property_readonly(
          "parameters",
          [](const Scenario &s) {
            py::dict d;
            for (const auto &p : vpFlightParameters::effective(s.config))
              d[py::str(p.first)] = p.second;
            return d;
          },
          "Every parameter's effective value as text, in the table's order.")
      .def("start_state", scenarioOf(&vpQuadrotorScenario::startState), "The vehicle's start state.")
      .def("vehicle_parameters", scenarioOf(&vpQuadrotorScenario::vehicleParameters),
           "The truth model's vehicle parameters.")
      .def("make_camera", scenarioOf(&vpQuadrotorScenario::makeCamera),
           "A new CameraSensor of the scenario (noise, dropout, latency, seed).")
      .def("target_position", targetOf(&vpSimulatedTarget::position), py::arg("t"),
           "Target position at time t (3, world, m).")
      .def("target_velocity", targetOf(&vpSimulatedTarget::velocity), py::arg("t"),
           "Target velocity at time t (3, world, m/s).")
      .def(
          "nmpc_config",
          [](const Scenario &s) {
            return vpQuadrotorNMPCController::makeConfig(*s.sc, s.config.controllers.nmpc,
                                                         s.config.controllers.nmpcActuationDelay);
          },
          "The ServoNMPCTrackingConfig the runner's NMPC flies: the library defaults with the --set parameters and "
          "the scenario's camera, vehicle limits, actuation lag and noise.")
      .def_property_readonly(
          "latency_steps", [](const Scenario &s) { return s.sc->makeCamera().getLatency(); },
          "Measurement latency, control steps.");

  m.def(
      "run_scenario",
      [](const std::string &name, const std::string &controller, const py::object &sets, const std::string &target) {
        Scenario s(name, sets);
        return s.run(controller, target);
      },
      py::arg("name"), py::arg("controller") = "nmpc", py::arg("sets") = py::none(), py::arg("target") = "point",
      "Fly the scenario name with controller (\"nmpc\" or \"ibvs\") and the --set parameters sets ({name: value}), "
      "as tutorial-nmpc-quadrotor --target point (the camera measures the target point) or --target apriltag (each "
      "step renders and detects an AprilTag at the target) does: returns (metrics, log), metrics the dict of its "
      "metrics.json, log a numpy structured array with the columns of its log.csv (plus solver_fallback and "
      "controller_threw), one row per control step. The GIL is released during the flight.");
  m.def("flight_parameter_names", &vpFlightParameters::names, "Every --set parameter name, in the table's order.");
  m.def("controller_names", &vpQuadrotorControllerFactory::names, "The controllers run_scenario() accepts.");
}
} // namespace vispnmpc_py
