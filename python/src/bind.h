/*
 * vispnmpc Python module: the pieces every binding file uses (the init functions of each file, the helpers of the
 * enums, the configuration structs, their fields and the tasks they configure). GPL-2.0-or-later.
 */
#ifndef VISPNMPC_PYTHON_BIND_H
#define VISPNMPC_PYTHON_BIND_H

#include "convert.h"

#include <visp3/sphere/vpFeatureSphereSO3.h>

#include <pybind11/stl.h>

#include <functional>
#include <initializer_list>
#include <string>
#include <type_traits>
#include <utility>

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

//! The enum E as the class \e name of \e scope (docstring \e doc) with the enumerators \e values ({name, value}).
//! In a class the enumerators are also attributes of the class (ServoNMPCConfig.CONSTRAINT_TTC); in the module they
//! stay in their enum (AprilTagFamily.TAG_36h11).
template <class E>
py::enum_<E> enumOf(const py::handle &scope, const char *name, const char *doc,
                    std::initializer_list<std::pair<const char *, E>> values)
{
  py::enum_<E> e(scope, name, doc);
  for (const auto &v : values)
    e.value(v.first, v.second);
  if (!py::isinstance<py::module_>(scope))
    e.export_values();
  return e;
}

//! The binding (object) -> numpy array of a getter f of T (a vector, matrix, rotation, pose or quaternion).
template <class T, class R> auto numpyOf(R (T::*f)() const)
{
  return [f](const T &t) { return toNumpy((t.*f)()); };
}

//! The binding (object) -> numpy array of a data member m of T.
template <class T, class V> auto numpyOfMember(V T::*m)
{
  return [m](const T &t) { return toNumpy(t.*m); };
}

//! The binding (object, v) of a setter f of T taking a vector: v checked to \e size entries (\e name in the message).
template <class T> auto vectorSetterOf(void (T::*f)(const vpColVector &), const char *name, int size)
{
  return [f, name, size](T &t, const py::object &v) { (t.*f)(toColVector(v, name, size)); };
}

//! \e doc with the default value \e v as Python shows it: "doc (default v)." (an enumerator by its name, a vector or
//! a matrix as a list).
template <class V> std::string withDefault(const char *doc, const V &v)
{
  std::string text;
  if constexpr (std::is_enum_v<V>)
    text = py::str(py::cast(v).attr("name"));
  else if constexpr (std::is_same_v<V, vpColVector> || std::is_same_v<V, vpRotationMatrix> ||
                     std::is_same_v<V, vpQuaternionVector>)
    text = py::repr(toNumpy(v).attr("tolist")());
  else
    text = py::repr(py::cast(v));
  return std::string(doc) + " (default " + text + ").";
}

//! One field of a struct C, bound under its C++ name by fields(): a property whose docstring is its description
//! followed by its default, read from a default-constructed C, so that the two cannot disagree.
template <class C> class Field
{
public:
  //! A field read and written as its own type (a number, a bool, an enumerator, a list, a bound class).
  template <class V>
  Field(const char *name, V C::*member, const char *doc)
      : bind_([=](py::class_<C> &cls, const C &defaults) {
          cls.def_readwrite(name, member, withDefault(doc, defaults.*member).c_str());
        })
  {
    static_assert(!std::is_same_v<V, vpColVector>, "a vpColVector field is bound with its size");
  }
  //! A vpColVector field as a 1-D float64 array, \e size entries when >= 0 (ValueError on assignment otherwise).
  Field(const char *name, vpColVector C::*member, int size, const char *doc)
      : bind_(
            numpyProperty(name, member, doc, [name, size](const py::object &v) { return toColVector(v, name, size); }))
  {
  }
  //! A vpRotationMatrix field as a (3, 3) float64 array (ValueError on assignment of a non-rotation).
  Field(const char *name, vpRotationMatrix C::*member, const char *doc)
      : bind_(numpyProperty(name, member, doc, [name](const py::object &v) { return toRotation(v, name); }))
  {
  }
  //! A vpQuaternionVector field as (x, y, z, w).
  Field(const char *name, vpQuaternionVector C::*member, const char *doc)
      : bind_(numpyProperty(name, member, doc, [name](const py::object &v) { return toQuaternion(v, name); }))
  {
  }
  void operator()(py::class_<C> &cls, const C &defaults) const { bind_(cls, defaults); }

private:
  using Bind = std::function<void(py::class_<C> &, const C &)>;
  // The member read as numpy and assigned through \e convert (Python object -> V, checked).
  template <class V, class F> static Bind numpyProperty(const char *name, V C::*member, const char *doc, F convert)
  {
    return [=](py::class_<C> &cls, const C &defaults) {
      cls.def_property(
          name, numpyOfMember(member), [member, convert](C &c, const py::object &v) { c.*member = convert(v); },
          withDefault(doc, defaults.*member).c_str());
    };
  }
  Bind bind_;
};

//! The fields \e list of C as properties of \e cls, in that order.
template <class C> void fields(py::class_<C> &cls, std::initializer_list<Field<C>> list)
{
  const C defaults;
  for (const Field<C> &f : list)
    f(cls, defaults);
}

//! A configuration struct C as the class \e name: \e doc, then what every configuration says; its default
//! constructor and validate(). The caller adds the fields.
template <class C> py::class_<C> configClass(py::module_ &m, const char *name, const char *doc)
{
  const std::string text = std::string(doc) + " The fields keep their C++ names and defaults (each field's "
                                              "docstring gives its own). validate() raises ValueError naming the "
                                              "first bad field.";
  py::class_<C> cls(m, name, text.c_str());
  cls.def(py::init<>(), "The C++ defaults.")
      .def("validate", &C::validate, "Raises ValueError naming the first bad field.");
  return cls;
}

//! A task T configured by a struct C (what T::getConfig() returns) as the class \e name (docstring \e doc), with the
//! members every such task has: the constructors T() and T(config), set_config() (\e setDoc) and the read-only config.
template <class T> py::class_<T> taskClass(py::module_ &m, const char *name, const char *doc, const char *setDoc)
{
  using C = std::decay_t<decltype(std::declval<const T &>().getConfig())>;
  py::class_<T> cls(m, name, doc);
  cls.def(py::init<>(), "With the default configuration.")
      .def(py::init<const C &>(), py::arg("config"), "With config (ValueError if invalid).")
      .def("set_config", &T::setConfig, py::arg("config"), setDoc)
      .def_property_readonly("config", &T::getConfig, py::return_value_policy::copy,
                             "A copy of the configuration (change it with set_config()).");
  return cls;
}

//! Runs \e f with the GIL released and returns its result (a C++ value: converted once the GIL is held again).
template <class F> auto withoutGil(F f)
{
  py::gil_scoped_release release;
  return f();
}

//! Runs \e f (returning a vpColVector: a command, a twist) with the GIL released, and returns its result as numpy.
template <class F> py::array_t<double> released(F f)
{
  return toNumpy(withoutGil(f));
}

//! One control step of a quadrotor task: v_W (3, world) and q_WB converted and checked with the GIL held, then
//! f(v_W, q_WB) (returning the command) run with the GIL released; the command as numpy.
template <class F> py::array_t<double> controlStep(const py::handle &v, const py::handle &q, F f)
{
  const vpColVector v_W = toColVector(v, "v_W", 3);
  const vpQuaternionVector q_WB = toQuaternion(q, "q_WB");
  return released([&] { return f(v_W, q_WB); });
}

// The bindings of a task's control steps, one per kind of input before the vehicle state (v_W, q_WB); A... are the
// member's trailing arguments after it (a latency), passed through.

//! The binding (task, v_W, q_WB, a...) -> command of a step from the vehicle state alone (a member f of T).
template <class T, class... A>
auto stateStepOf(vpColVector (T::*f)(const vpColVector &, const vpQuaternionVector &, A...))
{
  return [f](T &t, const py::object &v, const py::object &q, A... a) {
    return controlStep(v, q,
                       [&](const vpColVector &v_W, const vpQuaternionVector &q_WB) { return (t.*f)(v_W, q_WB, a...); });
  };
}

//! The binding (task, s, v_W, q_WB, a...) -> command of a step from a measured feature s (a member f of T).
template <class T, class... A>
auto featureStepOf(vpColVector (T::*f)(const vpFeatureSphereSO3 &, const vpColVector &, const vpQuaternionVector &,
                                       A...))
{
  return [f](T &t, const vpFeatureSphereSO3 &s, const py::object &v, const py::object &q, A... a) {
    return controlStep(
        v, q, [&](const vpColVector &v_W, const vpQuaternionVector &q_WB) { return (t.*f)(s, v_W, q_WB, a...); });
  };
}

//! The binding (task, n_C, r, v_W, q_WB, a...) -> command of a step from a bearing n_C (3, camera frame, checked with
//! the GIL held) and a range r (a member f of T).
template <class T, class... A>
auto bearingStepOf(vpColVector (T::*f)(const vpColVector &, double, const vpColVector &, const vpQuaternionVector &,
                                       A...))
{
  return [f](T &t, const py::object &n, double r, const py::object &v, const py::object &q, A... a) {
    const vpColVector n_C = toColVector(n, "n_C", 3);
    return controlStep(
        v, q, [&](const vpColVector &v_W, const vpQuaternionVector &q_WB) { return (t.*f)(n_C, r, v_W, q_WB, a...); });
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
