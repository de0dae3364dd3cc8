/*
 * vispnmpc Python module: vpServoNMPCCamera (eye-in-hand camera in velocity) and its configuration.
 * GPL-2.0-or-later.
 */
#include "bind.h"

#include <visp3/nmpc/vpServoNMPCCamera.h>
#include <visp3/nmpc/vpServoNMPCCameraConfig.h>

namespace vispnmpc_py {
void bindCamera(py::module_ &m)
{
  using C = vpServoNMPCCameraConfig;
  py::class_<C> c = configClass<C>(
      m, "ServoNMPCCameraConfig",
      "Every parameter of ServoNMPCCamera (vpServoNMPCCameraConfig), with the C++ defaults; the fields keep "
      "their C++ names. validate() raises ValueError naming the first bad field.",
      "The documented defaults (N = 10, dt = 0.04 s, 640x480 camera, f = 600 px).");
  c.def_readwrite("horizon", &C::horizon, "N, in [1, 200] (default 10).")
      .def_readwrite("dt", &C::dt, "Step, s, in (0, 1] (default 0.04).")
      .def_readwrite("cam", &C::cam, "Intrinsics (default 600, 600, 320, 240).")
      .def_readwrite("boundUMin", &C::boundUMin, "Image bound, pixels (default 10).")
      .def_readwrite("boundUMax", &C::boundUMax, "Image bound, pixels (default 630).")
      .def_readwrite("boundVMin", &C::boundVMin, "Image bound, pixels (default 10).")
      .def_readwrite("boundVMax", &C::boundVMax, "Image bound, pixels (default 470).")
      .def_readwrite("weightTangent", &C::weightTangent, "Weight on the squared tangent error (default 1).")
      .def_readwrite("weightRange", &C::weightRange, "Weight on the squared range error (default 1).")
      .def_readwrite("terminalWeight", &C::terminalWeight, "Factor on the last stage (default 10).")
      .def_readwrite("weightTranslation", &C::weightTranslation, "Effort on v^2 (default 0.02).")
      .def_readwrite("weightRotation", &C::weightRotation, "Effort on w^2 (default 0.02).")
      .def_readwrite("weightTranslationChange", &C::weightTranslationChange, "Smoothness on dv^2 (default 0.5).")
      .def_readwrite("weightRotationChange", &C::weightRotationChange, "Smoothness on dw^2 (default 0.5).")
      .def_readwrite("weightImageBound", &C::weightImageBound, "Image-bound penalty (default 1e5).")
      .def_readwrite("imageBoundSmoothing", &C::imageBoundSmoothing, "Image-bound hinge half-width (default 0.01).")
      .def_readwrite("distanceMin", &C::distanceMin, "Minimum point distance, m (default 0.2).")
      .def_readwrite("weightDistance", &C::weightDistance, "Distance penalty (default 1e5).")
      .def_readwrite("distanceSmoothing", &C::distanceSmoothing, "Distance hinge half-width, m (default 0.02).");
  vectorField(c, "twistMax", &C::twistMax, 6, "Per-axis twist bound (6, default (0.5, 0.5, 0.5, 1, 1, 1)).");
  c.def_readwrite("maxIterations", &C::maxIterations, "Iteration cap, in [1, 1000] (default 3).")
      .def_readwrite("maxSolveTime", &C::maxSolveTime, "Wall-time cap of one solve, s (default 0.02).");

  using T = vpServoNMPCCamera;
  py::class_<T> t(m, "ServoNMPCCamera",
                  "Model predictive IBVS of a velocity-controlled camera (vpServoNMPCCamera), on FeatureSphereSO3 "
                  "points. As vpServo: add the (current, desired) features once, update the current ones each "
                  "iteration (build_from_point()), call compute_control_law() for the twist (v, w) in the camera "
                  "frame. The GIL is released during the solve.");
  configuredTask<C>(t, "Task with the default ServoNMPCCameraConfig.", "Task with config (ValueError if invalid).",
                    "Replace the configuration (validated).")
      .def("add_feature", &T::addFeature, py::arg("s"), py::arg("s_star"), py::keep_alive<1, 2>(),
           py::keep_alive<1, 3>(),
           "Add a point: the current feature s (updated by the caller) and the desired one s_star; the task reads "
           "both at each call.")
      .def_property_readonly("number_of_features", &T::getNumberOfFeatures, "Features added.")
      .def("clear_features", &T::clearFeatures, "Remove every feature and reset the plan.")
      .def("set_camera_parameters", &T::setCameraParameters, py::arg("cam"), "Intrinsics of the image bound.")
      .def("set_image_bound", &T::setImageBound, py::arg("u_min"), py::arg("u_max"), py::arg("v_min"), py::arg("v_max"),
           "Image bound, pixels.")
      .def("set_velocity_limits", py::overload_cast<double, double>(&T::setVelocityLimits), py::arg("v_max"),
           py::arg("w_max"), "Per-axis twist bounds, m/s and rad/s.")
      .def("set_horizon", &T::setHorizon, py::arg("N"), py::arg("dt"), "Horizon N and step dt (s).")
      .def(
          "compute_control_law", [](T &t) { return released([&] { return t.computeControlLaw(); }); },
          "One control step: the twist (vx, vy, vz, wx, wy, wz) in the camera frame (m/s, rad/s).")
      .def("error", numpyOf(&T::getError),
           "Task error of the current features, 3 rows per feature (as FeatureSphereSO3.error()).")
      .def_property_readonly("predicted_twists", numpyOf(&T::getPredictedTwists), "(N, 6) planned twists.")
      .def_property_readonly("predicted_image_points", numpyOf(&T::getPredictedImagePoints),
                             "(N+1, 2M) predicted normalised image points (NaN behind the camera).")
      .def_property_readonly("last_solve_summary", &T::getLastSolveSummary, py::return_value_policy::copy,
                             "A copy of the ServoNMPCSummary of the last call.")
      .def("reset", &T::reset, "Forget the plan.");
}
} // namespace vispnmpc_py
