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
  py::class_<C> c = configClass<C>(m, "TargetMotionEstimatorConfig",
                                   "Every parameter of TargetMotionEstimator (vpTargetMotionEstimatorConfig).");
  enumOf<C::vpMotionModel>(c, "MotionModel", "Motion model of the target's acceleration.",
                           {{"MOTION_SINGER_ACCELERATION", C::MOTION_SINGER_ACCELERATION},
                            {"MOTION_SINGER_JERK", C::MOTION_SINGER_JERK},
                            {"MOTION_MANOEUVRE_JERK", C::MOTION_MANOEUVRE_JERK},
                            {"MOTION_MANOEUVRE_HARMONIC", C::MOTION_MANOEUVRE_HARMONIC}});
  fields(c, {
                {"dt", &C::dt, "Step of propagate(), s"},
                {"motionModel", &C::motionModel, "Motion model"},
                {"sigmaJerk", &C::sigmaJerk, "Jerk std of the manoeuvring jerk model, m/s^3"},
                {"sigmaJerkQuiet", &C::sigmaJerkQuiet, "Jerk std of the quiet jerk model, m/s^3"},
                {"manoeuvreFrequencies", &C::manoeuvreFrequencies, "Frequencies of the harmonic models, rad/s, a list"},
                {"adaptiveFrequency", &C::adaptiveFrequency, "Harmonic models follow the target"},
                {"frequencyWindow", &C::frequencyWindow, "Window of the frequency fit, s"},
                {"minPeriodicFraction", &C::minPeriodicFraction, "Variance fraction the fitted sinusoid must explain"},
                {"sigmaJerkPeriodic", &C::sigmaJerkPeriodic, "Jerk noise of the periodic model"},
                {"minManoeuvreFrequency", &C::minManoeuvreFrequency, "Lower clamp, rad/s"},
                {"maxManoeuvreFrequency", &C::maxManoeuvreFrequency, "Upper clamp, rad/s"},
                {"sigmaJerkHarmonic", &C::sigmaJerkHarmonic, "Jerk noise of the harmonic models"},
                {"initialJerkStd", &C::initialJerkStd, "Prior jerk std, m/s^3"},
                {"tau", &C::tau, "Singer time constant, s"},
                {"sigmaAcceleration", &C::sigmaAcceleration, "Manoeuvring acceleration std, m/s^2"},
                {"sigmaAccelerationQuiet", &C::sigmaAccelerationQuiet, "Quiet acceleration std"},
                {"restModel", &C::restModel, "Add the rest model"},
                {"sigmaDriftRest", &C::sigmaDriftRest, "Rest-model drift, m/sqrt(s)"},
                {"restEntryRate", &C::restEntryRate, "Switch rate into rest, 1/s"},
                {"modeSwitchRate", &C::modeSwitchRate, "Markov switch rate, 1/s"},
                {"interactingModels", &C::interactingModels, "Interacting multiple models; False: the single model"},
                {"pixelNoise", &C::pixelNoise, "Pixel noise std, px"},
                {"rangeNoise", &C::rangeNoise, "Relative range noise std"},
                {"velocityNoise", &C::velocityNoise, "Vehicle-velocity input std, m/s"},
                {"cam", &C::cam, "Intrinsics"},
                {"p_BC", &C::p_BC, 3, "Camera centre in the body frame, m"},
                {"R_BC", &C::R_BC, "Camera-to-body rotation"},
                {"initialVelocityStd", &C::initialVelocityStd, "Prior target velocity std, m/s"},
                {"initialAccelerationStd", &C::initialAccelerationStd, "Prior acceleration std"},
                {"maxLatencySteps", &C::maxLatencySteps, "Oldest accepted measurement, steps"},
                {"gateThreshold", &C::gateThreshold, "Chi-square gate on the NIS"},
                {"maxConsecutiveOutliers", &C::maxConsecutiveOutliers, "Re-initialise after this many outliers"},
                {"maxPositionStd", &C::maxPositionStd, "Trust threshold on the position std, m"},
                {"maxRelativePositionStd", &C::maxRelativePositionStd, "... or this fraction of the range"},
            });

  using E = vpTargetMotionEstimator;
  py::class_<E> e = taskClass<E>(
      m, "TargetMotionEstimator",
      "Kalman filter (IMM) of the target's position relative to the vehicle, its velocity and acceleration "
      "(world axes), from bearing + range measurements (vpTargetMotionEstimator). Each control step: "
      "propagate(v_W, q_WB), then update(n_C, r, steps_ago) when a measurement arrived.",
      "Validate and set the configuration; resets.");
  enumOf<E::vpUpdateStatus>(e, "UpdateStatus", "Outcome of update().",
                            {{"UPDATE_INITIALISED", E::UPDATE_INITIALISED},
                             {"UPDATE_ACCEPTED", E::UPDATE_ACCEPTED},
                             {"UPDATE_REJECTED_OUTLIER", E::UPDATE_REJECTED_OUTLIER},
                             {"UPDATE_REINITIALISED", E::UPDATE_REINITIALISED},
                             {"UPDATE_TOO_OLD", E::UPDATE_TOO_OLD}});
  e.def(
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
                             "Probability of the manoeuvre models.")
      .def_property_readonly("rest_probability", &E::getRestProbability, "Probability of the rest model.")
      .def_property_readonly("manoeuvre_frequency", &E::getManoeuvreFrequency, "Centre frequency, rad/s.")
      .def_property_readonly("relative_position", numpyOf(&E::getRelativePosition),
                             "p = target minus body origin (3, world axes, m).")
      .def_property_readonly("target_velocity", numpyOf(&E::getTargetVelocity), "Target velocity (3, world, m/s).")
      .def_property_readonly("target_acceleration", numpyOf(&E::getTargetAcceleration),
                             "Target acceleration (3, world, m/s^2).")
      .def_property_readonly("covariance", numpyOf(&E::getCovariance), "Covariance (9, 9) of [p, v_T, a_T].")
      .def_property_readonly("position_std", &E::getPositionStd, "Largest position std, m (inf before initialisation).")
      .def_property_readonly("velocity_std", &E::getVelocityStd, "Largest target-velocity std, m/s.")
      .def_property_readonly(
          "line_of_sight_std",
          [](const E &est) {
            double sp = 0.0, sv = 0.0;
            est.getLineOfSightStd(sp, sv);
            return py::make_tuple(sp, sv);
          },
          "(position std, velocity std) along the line of sight p / |p|, m and m/s (inf before initialisation).")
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
