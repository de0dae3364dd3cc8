/*
 * vispnmpc Python module: model predictive spherical IBVS on SO(3) for quadrotors, from Python with numpy.
 * The module's initialisation, the exception mapping and CameraParameters. GPL-2.0-or-later.
 */
#include "bind.h"

#include <visp3/core/vpException.h>
#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/vispnmpc_config.h>
#include <visp3/visual_features/vpFeatureException.h>
#include <visp3/vs/vpServoException.h>

namespace vispnmpc_py {
void bindCommon(py::module_ &m)
{
  // vpException -> Python, same message. Invalid values, dimensions, configurations and inputs (vpException::badValue
  // and dimensionError, every vpServoException, vpFeatureException::badInitializationError) -> ValueError; anything
  // else (I/O, fatal, not implemented) -> RuntimeError.
  py::register_exception_translator([](std::exception_ptr p) {
    if (!p)
      return;
    try {
      std::rethrow_exception(p);
    } catch (const vpServoException &e) {
      PyErr_SetString(PyExc_ValueError, e.getStringMessage().c_str());
    } catch (const vpFeatureException &e) {
      PyErr_SetString(e.getCode() == vpFeatureException::badInitializationError ? PyExc_ValueError : PyExc_RuntimeError,
                      e.getStringMessage().c_str());
    } catch (const vpException &e) {
      const bool value = e.getCode() == vpException::badValue || e.getCode() == vpException::dimensionError;
      PyErr_SetString(value ? PyExc_ValueError : PyExc_RuntimeError, e.getStringMessage().c_str());
    }
  });

  py::class_<vpCameraParameters>(m, "CameraParameters",
                                 "Pinhole intrinsics without distortion (ViSP's vpCameraParameters): focal lengths px, "
                                 "py and principal point u0, v0, in pixels.")
      .def(py::init([](double px, double py, double u0, double v0) {
             return vpCameraParameters(toFinite(px, "px"), toFinite(py, "py"), toFinite(u0, "u0"), toFinite(v0, "v0"));
           }),
           py::arg("px"), py::arg("py"), py::arg("u0"), py::arg("v0"),
           "Intrinsics from the focal lengths px, py and the principal point u0, v0 (pixels).")
      .def_property_readonly("px", &vpCameraParameters::get_px, "Focal length along u, pixels.")
      .def_property_readonly("py", &vpCameraParameters::get_py, "Focal length along v, pixels.")
      .def_property_readonly("u0", &vpCameraParameters::get_u0, "Principal point column, pixels.")
      .def_property_readonly("v0", &vpCameraParameters::get_v0, "Principal point row, pixels.")
      .def(
          "__eq__",
          [](const vpCameraParameters &a, const vpCameraParameters &b) {
            return a.get_px() == b.get_px() && a.get_py() == b.get_py() && a.get_u0() == b.get_u0() &&
                   a.get_v0() == b.get_v0();
          },
          py::is_operator())
      .def("__repr__", [](const py::object &self) {
        return reprOf(self, {"px", "py", "u0", "v0"});
      });

  m.def("tune_process_for_real_time", &vpNMPCSolver::tuneProcessForRealTime,
        "Process-wide tuning for the solver (vpNMPCSolver::tuneProcessForRealTime()): glibc's allocator keeps freed "
        "memory, Eigen runs single-threaded. No effect on results; call it once, as a control program does.");
}
} // namespace vispnmpc_py

PYBIND11_MODULE(vispnmpc, m)
{
  m.doc() = "Model predictive spherical image-based visual servoing on SO(3) for quadrotors (ViSP extension), with "
            "numpy arrays at the boundary: vectors are 1-D float64 arrays, matrices 2-D, quaternions (x, y, z, w), "
            "images uint8 arrays of shape (H, W). Errors: ValueError for invalid values, shapes, configurations and "
            "inputs, TypeError for a wrong type or dtype, RuntimeError otherwise. See doc/python.md.";
  m.attr("__version__") = VISPNMPC_VERSION_STR;
  m.attr("STANDARD_GRAVITY") = vpStandardGravity; // m/s^2, the default of every gravity (vispnmpc_config.h)
  vispnmpc_py::bindCommon(m);
  vispnmpc_py::bindFeature(m);
  vispnmpc_py::bindNMPC(m);
  vispnmpc_py::bindEstimation(m);
  vispnmpc_py::bindTracking(m);
  vispnmpc_py::bindCamera(m);
  vispnmpc_py::bindAprilTag(m);
  vispnmpc_py::bindQuadrotor(m);
}
