/*
 * vispnmpc Python module: vpServoNMPC (quadrotor task), its configuration, its plan and its summary.
 * GPL-2.0-or-later.
 */
#include "bind.h"

#include <algorithm>

#include <visp3/nmpc/vpNMPCPlan.h>
#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/nmpc/vpServoNMPCConfig.h>
#include <visp3/nmpc/vpServoNMPCSummary.h>

namespace vispnmpc_py {
namespace {
using Cfg = vpServoNMPCConfig;

// Number of stages of the plan: N + 1, none before the first plan.
py::ssize_t nbStages(const vpNMPCPlan &p)
{
  return p.empty() ? 0 : static_cast<py::ssize_t>(p.getHorizon()) + 1;
}

// The binding (plan) -> (N+1, dim) array of the stages k = 0 .. N of a per-stage vector accessor f of the plan
// (vpColVector, vpQuaternionVector).
template <class R> auto stageVectors(R (vpNMPCPlan::*f)(unsigned int) const, py::ssize_t dim)
{
  return [f, dim](const vpNMPCPlan &p) {
    const py::ssize_t n = nbStages(p);
    py::array_t<double> a({n, dim});
    double *out = a.mutable_data();
    for (py::ssize_t k = 0; k < n; ++k) {
      const R row = (p.*f)(static_cast<unsigned int>(k));
      std::copy(row.data, row.data + dim, out + k * dim);
    }
    return a;
  };
}

// The binding (plan) -> (N+1,) array of the stages k = 0 .. N of a per-stage scalar accessor f of the plan.
auto stageScalars(double (vpNMPCPlan::*f)(unsigned int) const)
{
  return [f](const vpNMPCPlan &p) {
    const py::ssize_t n = nbStages(p);
    py::array_t<double> a(n);
    double *out = a.mutable_data();
    for (py::ssize_t k = 0; k < n; ++k)
      out[k] = (p.*f)(static_cast<unsigned int>(k));
    return a;
  };
}

void bindConfig(py::module_ &m)
{
  py::class_<Cfg> c = configClass<Cfg>(m, "ServoNMPCConfig",
                                       "Every parameter of ServoNMPC (vpServoNMPCConfig). Units: m, s, rad, pixels; "
                                       "thrust mass-normalised (m/s^2).");
  enumOf<Cfg::vpConstraintType>(c, "ConstraintType", "Range-related soft constraint.",
                                {{"CONSTRAINT_NONE", Cfg::CONSTRAINT_NONE},
                                 {"CONSTRAINT_TTC", Cfg::CONSTRAINT_TTC},
                                 {"CONSTRAINT_DISTANCE", Cfg::CONSTRAINT_DISTANCE}});
  enumOf<Cfg::vpVisibilityType>(c, "VisibilityType", "Where the visibility constraint is evaluated.",
                                {{"VISIBILITY_OFF", Cfg::VISIBILITY_OFF},
                                 {"VISIBILITY_ACTUAL", Cfg::VISIBILITY_ACTUAL},
                                 {"VISIBILITY_VIRTUAL", Cfg::VISIBILITY_VIRTUAL}});
  enumOf<Cfg::vpSolverType>(c, "SolverType", "Implementation of the Levenberg-Marquardt iteration.",
                            {{"SOLVER_STRUCTURED", Cfg::SOLVER_STRUCTURED}, {"SOLVER_CERES", Cfg::SOLVER_CERES}});
  enumOf<Cfg::vpOutageMode>(c, "OutageMode", "What a step without a measurement does.",
                            {{"OUTAGE_REPLAY", Cfg::OUTAGE_REPLAY}, {"OUTAGE_PROPAGATE", Cfg::OUTAGE_PROPAGATE}});
  c.def(
      "build_from",
      [](Cfg &cfg, const vpCameraParameters &cam, const py::object &bMc, double uMin, double uMax, double vMin,
         double vMax, double rStar) { cfg.buildFrom(cam, toHomogeneous(bMc, "bMc"), uMin, uMax, vMin, vMax, rStar); },
      py::arg("cam"), py::arg("bMc"), py::arg("u_min"), py::arg("u_max"), py::arg("v_min"), py::arg("v_max"),
      py::arg("r_star"),
      "The camera part: intrinsics, extrinsics bMc (4, 4), image bound (pixels) and p* = (r* + p_BC,x, 0, 0).");
  fields(c, {
                {"horizon", &Cfg::horizon, "N, number of control intervals"},
                {"dt", &Cfg::dt, "Control step, s"},
                {"cam", &Cfg::cam, "Intrinsics"},
                {"boundUMin", &Cfg::boundUMin, "Image bound, pixels"},
                {"boundUMax", &Cfg::boundUMax, "Image bound, pixels"},
                {"boundVMin", &Cfg::boundVMin, "Image bound, pixels"},
                {"boundVMax", &Cfg::boundVMax, "Image bound, pixels"},
                {"p_BC", &Cfg::p_BC, 3, "Camera origin in the body frame, m"},
                {"R_BC", &Cfg::R_BC, "Camera axes in the body frame"},
                {"weightPosition", &Cfg::weightPosition, 3, "Q_p diagonal"},
                {"weightVelocity", &Cfg::weightVelocity, 3, "Q_v diagonal"},
                {"weightTilt", &Cfg::weightTilt, "Tilt weight"},
                {"weightPerception", &Cfg::weightPerception, "Perception weight on (n_x/n_z)^2"},
                {"weightThrust", &Cfg::weightThrust, "Weight on (c - STANDARD_GRAVITY)^2"},
                {"weightRates", &Cfg::weightRates, 3, "Weights on the body rates"},
                {"weightVisibility", &Cfg::weightVisibility, "Visibility penalty"},
                {"weightTtc", &Cfg::weightTtc, "Time-to-collision penalty"},
                {"weightDistance", &Cfg::weightDistance, "Distance penalty"},
                {"terminalWeight", &Cfg::terminalWeight, "Factor on the last stage's position and velocity terms"},
                {"weightTiltLimit", &Cfg::weightTiltLimit, "Tilt-limit penalty"},
                {"tiltMax", &Cfg::tiltMax, "Tilt of the tilt-limit penalty, rad"},
                {"tiltSafety", &Cfg::tiltSafety, "Tilt beyond which a levelling command is returned, rad"},
                {"constraint", &Cfg::constraint, "Range constraint"},
                {"visibility", &Cfg::visibility, "Visibility constraint"},
                {"tcMin", &Cfg::tcMin, "Minimum time to collision, s"},
                {"distanceMin", &Cfg::distanceMin,
                 "Safety distance r_min, m (CONSTRAINT_DISTANCE's bound; the tracking's standoff floor)"},
                {"weightSafetyDistance", &Cfg::weightSafetyDistance,
                 "Safety-distance penalty on r < distanceMin + safetyDistanceMargin (0: off)"},
                {"safetyDistanceMargin", &Cfg::safetyDistanceMargin,
                 "Margin above distanceMin the safety-distance penalty keeps, m"},
                {"thrustMin", &Cfg::thrustMin, "c_min, m/s^2"},
                {"thrustMax", &Cfg::thrustMax, "c_max, m/s^2"},
                {"rateXYMax", &Cfg::rateXYMax, "|w_x|, |w_y| limit, rad/s"},
                {"rateZMax", &Cfg::rateZMax, "|w_z| limit, rad/s"},
                {"maxIterations", &Cfg::maxIterations, "Iteration cap per step"},
                {"maxSolveTime", &Cfg::maxSolveTime, "Wall-time cap of one solve, s"},
                {"solver", &Cfg::solver, "Solver"},
                {"outageMode", &Cfg::outageMode, "Outage behaviour"},
                {"outageTimeout", &Cfg::outageTimeout, "Seconds without measurement before the safe hover"},
                {"desiredRelativePosition", &Cfg::desiredRelativePosition, 3, "Constant p*, world-aligned, m"},
                {"drag", &Cfg::drag, 3, "Linear drag of the prediction model, body axes, 1/s"},
                {"followTargetAcceleration", &Cfg::followTargetAcceleration,
                 "Reference tilt and thrust to the predicted target acceleration"},
                {"actuationDelay", &Cfg::actuationDelay, "Lag of the body-rate loop, s, in [0, dt]"},
                {"disturbanceTimeConstant", &Cfg::disturbanceTimeConstant,
                 "Time constant of the disturbance estimate, s; 0: off"},
                {"disturbanceMax", &Cfg::disturbanceMax, "Cap of the disturbance estimate, m/s^2"},
            });
}

void bindSummary(py::module_ &m)
{
  using S = vpServoNMPCSummary;
  py::class_<S> s(m, "ServoNMPCSummary",
                  "What the last control step did (vpServoNMPCSummary): status, solver iterations, costs, times and "
                  "the cost of each term of the problem.");
  enumOf<S::vpStatus>(s, "Status", "Outcome of a control step.",
                      {{"STATUS_NONE", S::STATUS_NONE},
                       {"STATUS_CONVERGED", S::STATUS_CONVERGED},
                       {"STATUS_ITERATION_LIMIT", S::STATUS_ITERATION_LIMIT},
                       {"STATUS_FALLBACK", S::STATUS_FALLBACK},
                       {"STATUS_OUTAGE_REPLAY", S::STATUS_OUTAGE_REPLAY},
                       {"STATUS_OUTAGE_PROPAGATED", S::STATUS_OUTAGE_PROPAGATED},
                       {"STATUS_HOVER", S::STATUS_HOVER},
                       {"STATUS_TILT_GUARD", S::STATUS_TILT_GUARD}});
  s.def_readonly("status", &S::status, "Outcome of the step.")
      .def_readonly("iterations", &S::iterations, "Levenberg-Marquardt iterations (0 without a solve).")
      .def_readonly("initialCost", &S::initialCost, "Cost of the warm start.")
      .def_readonly("finalCost", &S::finalCost, "Cost of the returned plan.")
      .def_readonly("solveTime", &S::solveTime, "Wall time of the whole control-law call, s.")
      .def_readonly("ceresTime", &S::ceresTime, "Solver total time, s.")
      .def_readonly("preprocessorTime", &S::preprocessorTime, "ceres::Solve() preprocessor time, s.")
      .def_readonly("jacobianTime", &S::jacobianTime, "Time in Jacobian evaluations, s.")
      .def_readonly("residualTime", &S::residualTime, "Time in residual evaluations, s.")
      .def_readonly("linearSolverTime", &S::linearSolverTime, "Time in the linear solver, s.")
      .def_readonly("ceresFallback", &S::ceresFallback, "ceres::Solve() stood in for the stage-wise solver.")
      .def_readonly("termination", &S::termination, "Solver termination type.")
      .def_readonly("message", &S::message, "Solver message, or the reason of a fallback.")
      .def_readonly("outageDuration", &S::outageDuration, "Time since the last measurement, s.")
      .def("term_names", &S::termNames, "Names of the terms of this step's problem, in residual-row order.")
      .def("term_cost", &S::termCost, py::arg("name"), "Cost of the term name; ValueError if it is not in the problem.")
      .def_property_readonly(
          "terms",
          [](const S &sum) {
            py::dict d;
            for (unsigned int i = 0; i < sum.nbTerms; ++i)
              d[sum.terms[i].name] = sum.terms[i].cost;
            return d;
          },
          "{name: cost} of every term of this step's problem (empty without a solve).")
      .def("__repr__", [](const py::object &self) {
        return reprOf(self, {"status", "iterations", "finalCost"});
      });
}

void bindPlan(py::module_ &m)
{
  using P = vpNMPCPlan;
  py::class_<P>(m, "NMPCPlan",
                "The plan of the last solve (vpNMPCPlan): N inputs u_0..u_{N-1} and the N + 1 predicted stages of "
                "their rollout, as per-stage arrays. Stage 0 is the state the solve started from.")
      .def_property_readonly("horizon", &P::getHorizon, "N (0 for an empty plan).")
      .def_property_readonly("empty", &P::empty, "True before the first plan.")
      .def_property_readonly("velocities", stageVectors(&P::velocity, 3), "(N+1, 3) vehicle velocities v_W, m/s.")
      .def_property_readonly("attitudes", stageVectors(&P::attitude, 4), "(N+1, 4) attitudes q_WB (x, y, z, w).")
      .def_property_readonly("tilts", stageScalars(&P::tilt), "(N+1,) tilt angles, rad.")
      .def_property_readonly("relative_positions", numpyOf(&P::getRelativePositions),
                             "(N+1, 3) relative positions p_k (target minus body origin, world axes), m.")
      .def_property_readonly("bearings", stageVectors(&P::bearing, 3), "(N+1, 3) unit bearings n_k, camera frame.")
      .def_property_readonly("ranges", stageScalars(&P::range), "(N+1,) ranges r_k, m.")
      .def_property_readonly("inputs", numpyOf(&P::getInputs), "(N, 4) inputs [c, wx, wy, wz].")
      .def_property_readonly("states", numpyOf(&P::getStates),
                             "(N+1, 12) stages [v_W (3), q_WB (x,y,z,w), q (x,y,z,w), r].")
      .def("feature", &P::feature, py::arg("k"), "The FeatureSphereSO3 of stage k (0..N).")
      .def(
          "rotation", [](const P &p, unsigned int k) { return toNumpy(p.rotation(k)); }, py::arg("k"),
          "R_WB of stage k, (3, 3).");
}

} // namespace

void bindNMPC(py::module_ &m)
{
  bindConfig(m);
  bindSummary(m);
  bindPlan(m);
  using T = vpServoNMPC;
  taskClass<T>(m, "ServoNMPC",
               "Model predictive spherical IBVS of a quadrotor with a front camera (vpServoNMPC). One call per "
               "control period returns the command u = [c, wx, wy, wz] (mass-normalised thrust m/s^2, body rates "
               "rad/s). v_W is the vehicle velocity (3, world, m/s), q_WB its attitude (x, y, z, w). Invalid input "
               "raises ValueError and leaves the task unchanged. The GIL is released during the solve.",
               "Replace the configuration (validated; a new N resets).")
      .def(
          "set_camera_extrinsics",
          [](T &t, const py::object &p, const py::object &R) {
            t.setCameraExtrinsics(toColVector(p, "p_BC", 3), toRotation(R, "R_BC"));
          },
          py::arg("p_BC"), py::arg("R_BC"), "Camera origin p_BC (3, m) and axes R_BC (3, 3) in the body frame.")
      .def("set_camera_parameters", &T::setCameraParameters, py::arg("cam"), "Intrinsics of the image bound.")
      .def("set_image_bound", &T::setImageBound, py::arg("u_min"), py::arg("u_max"), py::arg("v_min"), py::arg("v_max"),
           "Image bound of the visibility constraint, pixels.")
      .def("set_horizon", &T::setHorizon, py::arg("N"), py::arg("dt"), "Horizon N (> 0) and step dt (s).")
      .def("set_limits", &T::setLimits, py::arg("thrust_min"), py::arg("thrust_max"), py::arg("rate_xy_max"),
           py::arg("rate_z_max"), "Actuation limits (m/s^2, rad/s).")
      .def(
          "set_weights",
          [](T &t, const py::object &Qp, const py::object &Qv, double tilt, double perception, double thrust,
             const py::object &rates) {
            t.setWeights(toColVector(Qp, "Qp", 3), toColVector(Qv, "Qv", 3), tilt, perception, thrust,
                         toColVector(rates, "rates", 3));
          },
          py::arg("Qp"), py::arg("Qv"), py::arg("tilt"), py::arg("perception"), py::arg("thrust"), py::arg("rates"),
          "Objective weights (all >= 0).")
      .def("set_penalty_weights", &T::setPenaltyWeights, py::arg("visibility"), py::arg("ttc"), py::arg("distance"),
           "Soft-constraint penalty weights (>= 0).")
      .def("set_constraint", &T::setConstraint, py::arg("type"), py::arg("value"),
           "Range constraint with its parameter (t_c,min s for TTC, r_min m for distance).")
      .def("set_visibility", &T::setVisibility, py::arg("type"), "Visibility constraint variant.")
      .def("set_desired_relative_position", vectorSetterOf(&T::setDesiredRelativePosition, "p_star", 3),
           py::arg("p_star"), "Constant desired relative position p* (3, world-aligned, m).")
      .def(
          "set_desired_relative_position_horizon",
          [](T &t, const py::object &P) {
            t.setDesiredRelativePositionHorizon(toMatrix(P, "P_star", static_cast<int>(t.getConfig().horizon), 3));
          },
          py::arg("P_star"), "Time-varying reference (N, 3): row k is p* at stage k+1.")
      .def("set_target_velocity", vectorSetterOf(&T::setTargetVelocity, "v_T_W", 3), py::arg("v_T_W"),
           "Target velocity (3, world, m/s), constant over the horizon.")
      .def(
          "set_target_prediction",
          [](T &t, const py::object &D) {
            t.setTargetPrediction(toMatrix(D, "D_T", static_cast<int>(t.getConfig().horizon) + 1, 6));
          },
          py::arg("D_T"),
          "Per-stage target motion (N+1, 6): row k = [displacement from now (3, m), velocity (3, m/s)] at k dt, "
          "e.g. TargetMotionEstimator.predict_target_motion(N, dt).")
      .def("reset_target_velocity", &T::resetTargetVelocity, "Back to a static target.")
      .def("compute_control_law", featureStepOf(&T::computeControlLaw), py::arg("s"), py::arg("v_W"), py::arg("q_WB"),
           "One control step from the measured feature s (bearing and range): returns u = [c, wx, wy, wz].")
      .def("compute_control_law_from_bearing", bearingStepOf(&T::computeControlLawFromBearing), py::arg("n_C"),
           py::arg("r"), py::arg("v_W"), py::arg("q_WB"),
           "One control step from a bearing n_C (3, camera frame) and a range r (m).")
      .def("compute_control_law_without_measurement", stateStepOf(&T::computeControlLawWithoutMeasurement),
           py::arg("v_W"), py::arg("q_WB"),
           "One control step without a measurement (outage): replay or propagate-and-solve, safe hover after "
           "outageTimeout; hover before any measurement.")
      .def("compute_control_law_from_prediction", bearingStepOf(&T::computeControlLawFromPrediction), py::arg("n_C"),
           py::arg("r"), py::arg("v_W"), py::arg("q_WB"),
           "An outage step solved from a predicted bearing and range (counted towards the outage timeout).")
      .def("compute_safe_hover", stateStepOf(&T::computeSafeHover), py::arg("v_W"), py::arg("q_WB"),
           "The safe hover command: brake to rest and level.")
      .def("reset", &T::reset, "Forget the plan and the outage state.")
      .def_property_readonly("plan", &T::getPlan, py::return_value_policy::copy, "A copy of the current NMPCPlan.")
      .def_property_readonly("last_solve_summary", &T::getLastSolveSummary, py::return_value_policy::copy,
                             "A copy of the ServoNMPCSummary of the last call.")
      .def_property_readonly("last_solve_status", &T::getLastSolveStatus, "Status of the last call.");
}
} // namespace vispnmpc_py
