/*
 * vispnmpc Python module: vpTargetMotionEstimator and its configuration. GPL-2.0-or-later.
 */
#include "bind.h"

#include <visp3/estimation/vpTargetMotionEstimator.h>
#include <visp3/estimation/vpTargetMotionEstimatorConfig.h>

namespace vispnmpc_py {
void bindEstimation(py::module_ &m)
{
  using C = vpTargetMotionEstimatorConfig;
  py::class_<C> c = configClass<C>(
      m, "TargetMotionEstimatorConfig",
      "Every parameter of TargetMotionEstimator (vpTargetMotionEstimatorConfig), with the C++ defaults; the fields "
      "keep their C++ names. validate() raises ValueError naming the first bad field.",
      "The documented defaults (20 Hz, IMM of a quiet Singer, an adaptive harmonic and a rest model).");
  py::enum_<C::vpMotionModel>(c, "MotionModel", "Motion model of the target's acceleration.")
      .value("MOTION_SINGER_ACCELERATION", C::MOTION_SINGER_ACCELERATION)
      .value("MOTION_SINGER_JERK", C::MOTION_SINGER_JERK)
      .value("MOTION_MANOEUVRE_JERK", C::MOTION_MANOEUVRE_JERK)
      .value("MOTION_MANOEUVRE_HARMONIC", C::MOTION_MANOEUVRE_HARMONIC)
      .export_values();
  c.def_readwrite("dt", &C::dt, "Step of propagate(), s (default 0.05).")
      .def_readwrite("motionModel", &C::motionModel, "Motion model (default MOTION_MANOEUVRE_HARMONIC).")
      .def_readwrite("sigmaJerk", &C::sigmaJerk, "Jerk std of the manoeuvring jerk model, m/s^3 (default 10).")
      .def_readwrite("sigmaJerkQuiet", &C::sigmaJerkQuiet, "Jerk std of the quiet jerk model, m/s^3 (default 3).")
      .def_readwrite("manoeuvreFrequencies", &C::manoeuvreFrequencies,
                     "Frequencies of the harmonic models, rad/s (list, default [1.0]).")
      .def_readwrite("adaptiveFrequency", &C::adaptiveFrequency, "Harmonic models follow the target (default True).")
      .def_readwrite("frequencyTimeConstant", &C::frequencyTimeConstant, "Frequency averaging time, s (default 4).")
      .def_readwrite("minManoeuvreFrequency", &C::minManoeuvreFrequency, "Lower clamp, rad/s (default 0.3).")
      .def_readwrite("maxManoeuvreFrequency", &C::maxManoeuvreFrequency, "Upper clamp, rad/s (default 3).")
      .def_readwrite("sigmaJerkHarmonic", &C::sigmaJerkHarmonic, "Jerk noise of the harmonic models (default 1).")
      .def_readwrite("initialJerkStd", &C::initialJerkStd, "Prior jerk std, m/s^3 (default 5).")
      .def_readwrite("tau", &C::tau, "Singer time constant, s (default 1).")
      .def_readwrite("sigmaAcceleration", &C::sigmaAcceleration, "Manoeuvring acceleration std, m/s^2 (default 6).")
      .def_readwrite("sigmaAccelerationQuiet", &C::sigmaAccelerationQuiet, "Quiet acceleration std (default 2).")
      .def_readwrite("restModel", &C::restModel, "Add the rest model (default True).")
      .def_readwrite("sigmaDriftRest", &C::sigmaDriftRest, "Rest-model drift, m/sqrt(s) (default 0.01).")
      .def_readwrite("restEntryRate", &C::restEntryRate, "Switch rate into rest, 1/s (default 1e-4).")
      .def_readwrite("modeSwitchRate", &C::modeSwitchRate, "Markov switch rate, 1/s (default 0.5).")
      .def_readwrite("interactingModels", &C::interactingModels, "IMM (True, default) or the single model.")
      .def_readwrite("pixelNoise", &C::pixelNoise, "Pixel noise std, px (default 1).")
      .def_readwrite("rangeNoise", &C::rangeNoise, "Relative range noise std (default 0.03).")
      .def_readwrite("velocityNoise", &C::velocityNoise, "Vehicle-velocity input std, m/s (default 0.05).")
      .def_readwrite("cam", &C::cam, "Intrinsics (default px = py = 448.1, u0 = 376, v0 = 240).");
  vectorField(c, "p_BC", &C::p_BC, 3, "Camera centre in the body frame, m (default (0.1, 0, 0)).");
  rotationField(c, "R_BC", &C::R_BC, "Camera-to-body rotation (default front looking).");
  c.def_readwrite("initialVelocityStd", &C::initialVelocityStd, "Prior target velocity std, m/s (default 3).")
      .def_readwrite("initialAccelerationStd", &C::initialAccelerationStd, "Prior acceleration std (default 3).")
      .def_readwrite("maxLatencySteps", &C::maxLatencySteps, "Oldest accepted measurement, steps (default 20).")
      .def_readwrite("gateThreshold", &C::gateThreshold, "Chi-square gate on the NIS (default 16.27).")
      .def_readwrite("maxConsecutiveOutliers", &C::maxConsecutiveOutliers, "Re-initialise after (default 5).")
      .def_readwrite("maxPositionStd", &C::maxPositionStd, "Trust threshold on the position std, m (default 1).")
      .def_readwrite("maxRelativePositionStd", &C::maxRelativePositionStd,
                     "... or this fraction of the range "
                     "(default 0.2).");

  using E = vpTargetMotionEstimator;
  py::class_<E> e(m, "TargetMotionEstimator",
                  "Kalman filter (IMM) of the target's position relative to the vehicle, its velocity and acceleration "
                  "(world axes), from bearing + range measurements (vpTargetMotionEstimator). Each control step: "
                  "propagate(v_W, q_WB), then update(n_C, r, steps_ago) when a measurement arrived.");
  py::enum_<E::vpUpdateStatus>(e, "UpdateStatus", "Outcome of update().")
      .value("UPDATE_INITIALISED", E::UPDATE_INITIALISED)
      .value("UPDATE_ACCEPTED", E::UPDATE_ACCEPTED)
      .value("UPDATE_REJECTED_OUTLIER", E::UPDATE_REJECTED_OUTLIER)
      .value("UPDATE_REINITIALISED", E::UPDATE_REINITIALISED)
      .value("UPDATE_TOO_OLD", E::UPDATE_TOO_OLD)
      .export_values();
  configuredTask<C>(e, "Estimator with the default configuration.", "Estimator with config (ValueError if invalid).",
                    "Validate and set the configuration; resets.")
      .def(
          "propagate",
          [](E &est, const py::object &v, const py::object &q) {
            est.propagate(toColVector(v, "v_W", 3), toQuaternion(q, "q_WB"));
          },
          py::arg("v_W"), py::arg("q_WB"),
          "Advance one step of dt; v_W (3, world, m/s) and q_WB (x, y, z, w) are the vehicle's at the new time.")
      .def(
          "update",
          [](E &est, const py::object &n, double r, unsigned int stepsAgo) {
            return est.update(toColVector(n, "n_C", 3), r, stepsAgo);
          },
          py::arg("n_C"), py::arg("r"), py::arg("steps_ago") = 0,
          "Fuse a bearing n_C (3, camera frame, n_z > 0) and a range r (m) measured steps_ago steps before now "
          "(latency); returns the UpdateStatus.")
      .def("reset", &E::reset, "Forget the state, the history and the counters.")
      .def_property_readonly("initialised", &E::isInitialised, "A measurement has initialised the filter.")
      .def_property_readonly("trustworthy", &E::isTrustworthy, "Initialised and the position std small enough.")
      .def_property_readonly("manoeuvre_probability", &E::getManoeuvreProbability,
                             "Probability of the manoeuvre "
                             "models.")
      .def_property_readonly("rest_probability", &E::getRestProbability, "Probability of the rest model.")
      .def_property_readonly("manoeuvre_frequency", &E::getManoeuvreFrequency, "Centre frequency, rad/s.")
      .def_property_readonly("relative_position", numpyOf(&E::getRelativePosition),
                             "p = target minus body origin (3, world axes, m).")
      .def_property_readonly("target_velocity", numpyOf(&E::getTargetVelocity), "Target velocity (3, world, m/s).")
      .def_property_readonly("target_acceleration", numpyOf(&E::getTargetAcceleration),
                             "Target acceleration (3, world, m/s^2).")
      .def_property_readonly("covariance", numpyOf(&E::getCovariance), "Covariance (9, 9) of [p, v_T, a_T].")
      .def_property_readonly("position_std", &E::getPositionStd,
                             "Largest position std, m (inf before "
                             "initialisation).")
      .def_property_readonly("velocity_std", &E::getVelocityStd, "Largest target-velocity std, m/s.")
      .def(
          "predict_target_motion",
          [](const E &est, unsigned int N, double dt) { return toNumpy(est.predictTargetMotion(N, dt)); }, py::arg("N"),
          py::arg("dt"),
          "Mean target motion over N steps of dt: (N+1, 6), row k = [displacement (3, m), velocity (3, m/s)].")
      .def_property_readonly("last_nis", &E::getLastNIS, "NIS of the last update.")
      .def_property_readonly("outlier_count", &E::getOutlierCount, "Measurements rejected by the gate.")
      .def_property_readonly("update_count", &E::getUpdateCount, "Measurements fused.")
      .def_property_readonly("steps_since_update", &E::getStepsSinceUpdate, "Steps since the last fused one.");
}
} // namespace vispnmpc_py
