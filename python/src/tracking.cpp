/*
 * vispnmpc Python module: vpServoNMPCTracking (task + target-motion estimator) and its configuration.
 * GPL-2.0-or-later.
 */
#include "bind.h"

#include <visp3/nmpc/vpServoNMPCTracking.h>

namespace vispnmpc_py {
void bindTracking(py::module_ &m)
{
  using C = vpServoNMPCTrackingConfig;
  py::class_<C> c = configClass<C>(m, "ServoNMPCTrackingConfig",
                                   "Configuration of ServoNMPCTracking (vpServoNMPCTrackingConfig): the task's, the "
                                   "estimator's (its dt, cam, p_BC and R_BC are always the task's) and "
                                   "the coupling's settings.");
  // The nested configurations, changed in place; their defaults are their classes'.
  c.def_readwrite("task", &C::task, "The ServoNMPCConfig (modified in place: cfg.task.horizon = 30).")
      .def_readwrite("estimator", &C::estimator, "The TargetMotionEstimatorConfig.");
  fields(c, {{"maxPredictionVelocityStd", &C::maxPredictionVelocityStd,
              "Plan with the estimator's prediction once the target-velocity std is at most this, m/s"},
             {"standoffConfidence", &C::standoffConfidence,
              "Standoff r_s = max(|p*|, r_min + k (sigma_p + T sigma_v)): the confidence factor k (0: off)"},
             {"standoffLookahead", &C::standoffLookahead, "T of the standoff, s"}});
  c.def(
      "build_from",
      [](C &c, const vpCameraParameters &cam, const py::object &bMc, double uMin, double uMax, double vMin, double vMax,
         double rStar, double dt) { c.buildFrom(cam, toHomogeneous(bMc, "bMc"), uMin, uMax, vMin, vMax, rStar, dt); },
      py::arg("cam"), py::arg("bMc"), py::arg("u_min"), py::arg("u_max"), py::arg("v_min"), py::arg("v_max"),
      py::arg("r_star"), py::arg("dt"),
      "The camera part (intrinsics, extrinsics bMc (4, 4), image bound in pixels, r*) and the control period dt.");

  using T = vpServoNMPCTracking;
  taskClass<T>(m, "ServoNMPCTracking",
               "Model predictive spherical IBVS after a moving target (vpServoNMPCTracking): a "
               "TargetMotionEstimator filters the detections and predicts the target over the horizon, a ServoNMPC "
               "plans from it. Call it once per frame, with the detection or without one; returns u = [c, wx, wy, "
               "wz]. The GIL is released during the call.",
               "Replace the configuration (validated).")
      .def("compute_control_law", featureStepOf(&T::computeControlLaw), py::arg("s"), py::arg("v_W"), py::arg("q_WB"),
           py::arg("latency_steps") = 0,
           "A control period with a detection s (bearing and range) taken latency_steps periods ago.")
      .def("compute_control_law_from_bearing", bearingStepOf(&T::computeControlLawFromBearing), py::arg("n_C"),
           py::arg("r"), py::arg("v_W"), py::arg("q_WB"), py::arg("latency_steps") = 0,
           "As compute_control_law() from a bearing n_C (3, camera frame, n_z > 0) and a range r (m).")
      .def("compute_control_law_without_measurement", stateStepOf(&T::computeControlLawWithoutMeasurement),
           py::arg("v_W"), py::arg("q_WB"), "A control period without a detection.")
      .def("set_target_velocity", vectorSetterOf(&T::setTargetVelocity, "v_T_W", 3), py::arg("v_T_W"),
           "A known target velocity (3, world, m/s), held over the horizon from the next call.")
      .def("reset_target_velocity", &T::resetTargetVelocity, "Back to the estimator's prediction.")
      .def("reset", &T::reset, "Forget the estimate, the plan and the outage state.")
      .def_property_readonly(
          "task", &T::getTask, py::return_value_policy::reference_internal,
          "The ServoNMPC (read it: plan, last_solve_summary, config; its setters would bypass the tracking).")
      .def_property_readonly("estimator", &T::getEstimator, py::return_value_policy::reference_internal,
                             "The TargetMotionEstimator (relative position, target velocity, covariance).")
      .def_property_readonly("last_solve_summary", &T::getLastSolveSummary, py::return_value_policy::copy,
                             "A copy of the task's last ServoNMPCSummary.")
      .def_property_readonly("last_solve_ok", &T::lastSolveOk, "This frame had a detection and the task solved.")
      .def_property_readonly("prediction_used", &T::isPredictionUsed,
                             "The last call planned with the estimator's prediction.")
      .def_property_readonly("standoff", &T::getStandoff, "The standoff r_s of the last plan, m.");
}
} // namespace vispnmpc_py
