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
  py::class_<C> c =
      configClass<C>(m, "ServoNMPCCameraConfig", "Every parameter of ServoNMPCCamera (vpServoNMPCCameraConfig).");
  fields(c, {
                {"horizon", &C::horizon, "N, in [1, 200]"},
                {"dt", &C::dt, "Step, s, in (0, 1]"},
                {"cam", &C::cam, "Intrinsics"},
                {"boundUMin", &C::boundUMin, "Image bound, pixels"},
                {"boundUMax", &C::boundUMax, "Image bound, pixels"},
                {"boundVMin", &C::boundVMin, "Image bound, pixels"},
                {"boundVMax", &C::boundVMax, "Image bound, pixels"},
                {"weightTangent", &C::weightTangent, "Weight on the squared tangent error"},
                {"weightRange", &C::weightRange, "Weight on the squared range error"},
                {"terminalWeight", &C::terminalWeight, "Factor on the last stage"},
                {"weightTranslation", &C::weightTranslation, "Effort on v^2"},
                {"weightRotation", &C::weightRotation, "Effort on w^2"},
                {"weightTranslationChange", &C::weightTranslationChange, "Smoothness on dv^2"},
                {"weightRotationChange", &C::weightRotationChange, "Smoothness on dw^2"},
                {"weightImageBound", &C::weightImageBound, "Image-bound penalty"},
                {"imageBoundSmoothing", &C::imageBoundSmoothing, "Image-bound hinge half-width"},
                {"distanceMin", &C::distanceMin, "Minimum point distance, m"},
                {"weightDistance", &C::weightDistance, "Distance penalty"},
                {"distanceSmoothing", &C::distanceSmoothing, "Distance hinge half-width, m"},
                {"twistMax", &C::twistMax, 6, "Per-axis twist bound, 6 entries"},
                {"maxIterations", &C::maxIterations, "Iteration cap, in [1, 1000]"},
                {"maxSolveTime", &C::maxSolveTime, "Wall-time cap of one solve, s"},
            });

  using T = vpServoNMPCCamera;
  taskClass<T>(m, "ServoNMPCCamera",
               "Model predictive IBVS of a velocity-controlled camera (vpServoNMPCCamera), on FeatureSphereSO3 "
               "points. As vpServo: add the (current, desired) features once, update the current ones each "
               "iteration (build_from_point()), call compute_control_law() for the twist (v, w) in the camera "
               "frame. The GIL is released during the solve.",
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
