/*
 * vispnmpc Python module: the pieces every binding file uses (the init functions of each file and the property
 * helpers of the configuration structs). GPL-2.0-or-later.
 */
#ifndef VISPNMPC_PYTHON_BIND_H
#define VISPNMPC_PYTHON_BIND_H

#include "convert.h"

#include <pybind11/stl.h>

namespace vispnmpc_py {
// One function per binding file, called in this order by the module's initialisation.
void bindCommon(py::module_ &m);     // module.cpp: CameraParameters, exceptions
void bindFeature(py::module_ &m);    // feature.cpp: FeatureSphereSO3, SphereSO3
void bindNMPC(py::module_ &m);       // nmpc.cpp: ServoNMPCConfig, ServoNMPC, NMPCPlan, ServoNMPCSummary
void bindEstimation(py::module_ &m); // estimation.cpp: TargetMotionEstimatorConfig, TargetMotionEstimator
void bindTracking(py::module_ &m);   // tracking.cpp: ServoNMPCTrackingConfig, ServoNMPCTracking
void bindCamera(py::module_ &m);     // camera.cpp: ServoNMPCCameraConfig, ServoNMPCCamera
void bindAprilTag(py::module_ &m);   // apriltag.cpp: AprilTagFeatureDetector, AprilTagDetection, AprilTagSequence
void bindQuadrotor(py::module_ &m);  // quadrotor.cpp: QuadrotorSimulator, Scenario, run_scenario

//! A configuration struct C as the class \e name (docstring \e doc): its default constructor (\e defaultsDoc) and
//! validate() (\e validateDoc); the caller adds the fields.
template <class C>
py::class_<C> configClass(py::module_ &m, const char *name, const char *doc, const char *defaultsDoc,
                          const char *validateDoc = "Raises ValueError naming the first invalid field.")
{
  py::class_<C> cls(m, name, doc);
  cls.def(py::init<>(), defaultsDoc).def("validate", &C::validate, validateDoc);
  return cls;
}

//! The members every task T configured by a C has: the constructors T() (\e defaultDoc) and T(config)
//! (\e configDoc), set_config() (\e setDoc) and the read-only config (\e getDoc).
template <class C, class T>
py::class_<T> &configuredTask(py::class_<T> &cls, const char *defaultDoc, const char *configDoc, const char *setDoc,
                              const char *getDoc = "A copy of the configuration.")
{
  return cls.def(py::init<>(), defaultDoc)
      .def(py::init<const C &>(), py::arg("config"), configDoc)
      .def("set_config", &T::setConfig, py::arg("config"), setDoc)
      .def_property_readonly("config", &T::getConfig, py::return_value_policy::copy, getDoc);
}

//! A vpColVector field as a 1-D float64 property (\e size entries when >= 0; checked on assignment).
template <class C>
void vectorField(py::class_<C> &cls, const char *name, vpColVector C::*field, int size, const char *doc)
{
  cls.def_property(
      name, [field](const C &c) { return toNumpy(c.*field); },
      [field, name, size](C &c, const py::object &v) { c.*field = toColVector(v, name, size); }, doc);
}

//! A vpRotationMatrix field as a (3, 3) float64 property.
template <class C> void rotationField(py::class_<C> &cls, const char *name, vpRotationMatrix C::*field, const char *doc)
{
  cls.def_property(
      name, [field](const C &c) { return toNumpy(c.*field); },
      [field, name](C &c, const py::object &v) { c.*field = toRotation(v, name); }, doc);
}

//! The binding (object) -> numpy array of a getter f of T (a vector, matrix, rotation, pose or quaternion).
template <class T, class R> auto numpyOf(R (T::*f)() const)
{
  return [f](const T &t) { return toNumpy((t.*f)()); };
}

//! Runs \e f (returning a vpColVector: a command, a twist) with the GIL released, and returns its result as numpy.
template <class F> py::array_t<double> released(F f)
{
  vpColVector u;
  {
    py::gil_scoped_release release;
    u = f();
  }
  return toNumpy(u);
}

//! One control step of a quadrotor task: v_W (3, world) and q_WB converted and checked with the GIL held, then
//! f(v_W, q_WB) (returning the command) run with the GIL released; the command as numpy.
template <class F> py::array_t<double> controlStep(const py::handle &v, const py::handle &q, F f)
{
  const vpColVector v_W = toColVector(v, "v_W", 3);
  const vpQuaternionVector q_WB = toQuaternion(q, "q_WB");
  return released([&] { return f(v_W, q_WB); });
}

//! As controlStep(), with the bearing n_C (3, camera frame) of a measurement or a prediction.
template <class F> py::array_t<double> bearingStep(const py::handle &n, const py::handle &v, const py::handle &q, F f)
{
  const vpColVector n_C = toColVector(n, "n_C", 3);
  return controlStep(v, q, [&](const vpColVector &v_W, const vpQuaternionVector &q_WB) { return f(n_C, v_W, q_WB); });
}

//! The binding (task, v_W, q_WB) -> command of a task's step from the vehicle state alone (a member f of T).
template <class T> auto stateStepOf(vpColVector (T::*f)(const vpColVector &, const vpQuaternionVector &))
{
  return [f](T &t, const py::object &v, const py::object &q) {
    return controlStep(v, q, [&](const vpColVector &v_W, const vpQuaternionVector &q_WB) { return (t.*f)(v_W, q_WB); });
  };
}

//! The binding (task, n_C, r, v_W, q_WB) -> command of a task's step from a bearing and a range (a member f of T).
template <class T>
auto bearingStepOf(vpColVector (T::*f)(const vpColVector &, double, const vpColVector &, const vpQuaternionVector &))
{
  return [f](T &t, const py::object &n, double r, const py::object &v, const py::object &q) {
    return bearingStep(n, v, q, [&](const vpColVector &n_C, const vpColVector &v_W, const vpQuaternionVector &q_WB) {
      return (t.*f)(n_C, r, v_W, q_WB);
    });
  };
}

//! __repr__ listing the given properties: ClassName(a=..., b=...).
inline std::string reprOf(const py::object &self, std::initializer_list<const char *> names)
{
  std::string s = std::string(py::str(py::type::of(self).attr("__name__"))) + "(";
  bool first = true;
  for (const char *n : names) {
    s += std::string(first ? "" : ", ") + n + "=" + std::string(py::repr(self.attr(n)));
    first = false;
  }
  return s + ")";
}
} // namespace vispnmpc_py

#endif
