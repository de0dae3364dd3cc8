/*
 * vispnmpc Python module: the spherical feature (vpFeatureSphereSO3) and its SO(3) element (vpSphereSO3).
 * GPL-2.0-or-later.
 */
#include "bind.h"

#include <visp3/core/vpPoint.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/sphere/vpSphereSO3.h>

namespace vispnmpc_py {
namespace {
vpFeatureSphereSO3 fromPoint(const py::object &P_c)
{
  const vpColVector c = toColVector(P_c, "P_c", 3);
  vpPoint P;
  P.set_X(c[0]);
  P.set_Y(c[1]);
  P.set_Z(c[2]);
  vpFeatureSphereSO3 s;
  s.buildFrom(P);
  return s;
}
vpFeatureSphereSO3 fromBearing(const py::object &bearing, double range)
{
  vpFeatureSphereSO3 s;
  s.buildFrom(toColVector(bearing, "bearing", 3), range);
  return s;
}
} // namespace

void bindFeature(py::module_ &m)
{
  py::class_<vpSphereSO3>(
      m, "SphereSO3",
      "A bearing on S^2 represented by a rotation q in SO(3) (vpSphereSO3): bearing n(q) = C(q) e_z. "
      "boxplus(a) moves it along the 2-vector a of its tangent plane; boxminus(q2) is the tangent "
      "2-vector at q2 that reaches it: q2.boxplus(q.boxminus(q2)) has q's bearing.")
      .def(py::init<>(), "The identity: bearing (0, 0, 1), the optical axis.")
      .def(py::init([](const py::object &q) { return vpSphereSO3(toQuaternion(q, "q")); }), py::arg("q"),
           "From a quaternion (x, y, z, w) (normalised).")
      .def_static(
          "from_bearing", [](const py::object &n) { return vpSphereSO3::fromBearing(toColVector(n, "n", 3)); },
          py::arg("n"), "The minimal rotation from (0, 0, 1) to the bearing n (3, non-zero, normalised here).")
      .def_static(
          "from_image_point",
          [](double x, double y) { return vpSphereSO3::fromImagePoint(toFinite(x, "x"), toFinite(y, "y")); },
          py::arg("x"), py::arg("y"), "The bearing of the normalised image point (x, y).")
      .def_property_readonly("bearing", numpyOf(&vpSphereSO3::bearing), "Unit bearing n(q) (3).")
      .def_property_readonly("quaternion", numpyOf(&vpSphereSO3::quaternion), "q as (x, y, z, w).")
      .def_property_readonly("rotation", numpyOf(&vpSphereSO3::rotation), "C(q), (3, 3).")
      .def_property_readonly("tangent_basis", numpyOf(&vpSphereSO3::tangentBasis),
                             "N(q) = [C e_x, C e_y], (3, 2): the tangent plane's basis.")
      .def(
          "boxplus", [](const vpSphereSO3 &q, const py::object &a) { return q.boxplus(toColVector(a, "a", 2)); },
          py::arg("a"), "q [+] a: the element reached along the tangent 2-vector a (radians).")
      .def(
          "boxminus", [](const vpSphereSO3 &q, const vpSphereSO3 &q2) { return toNumpy(q.boxminus(q2)); },
          py::arg("q2"), "q [-] q2: the tangent 2-vector at q2 (radians) with q2.boxplus(q [-] q2) = q (same bearing).")
      .def("angle_to", &vpSphereSO3::angleTo, py::arg("q2"), "Angle between the two bearings, rad.")
      .def("__repr__", [](const py::object &self) { return reprOf(self, {"bearing"}); });

  py::class_<vpFeatureSphereSO3>(
      m, "FeatureSphereSO3",
      "Spherical point feature (vpFeatureSphereSO3): the bearing of a 3D point seen from the camera as an SO(3) "
      "element and its range r. Default: bearing (0, 0, 1), range 1. Bad input (range <= 0, NaN, zero bearing) "
      "raises ValueError and leaves the feature unchanged.")
      .def(py::init<>(), "The identity element: bearing (0, 0, 1), range 1.")
      .def_static("from_point", &fromPoint, py::arg("P_c"),
                  "Feature of a point with camera-frame coordinates P_c = (X, Y, Z): bearing P_c/|P_c|, range |P_c|.")
      .def_static("from_bearing", &fromBearing, py::arg("bearing"), py::arg("range"),
                  "Feature from a bearing (3, non-zero, normalised here) and a range (m, > 0).")
      .def_static(
          "from_normalized",
          [](double x, double y, double Z) {
            vpFeatureSphereSO3 s;
            s.buildFrom(x, y, Z);
            return s;
          },
          py::arg("x"), py::arg("y"), py::arg("Z"),
          "Feature of the point Z (x, y, 1): normalised coordinates, depth Z > 0.")
      .def_static(
          "from_pixel",
          [](double u, double v, const vpCameraParameters &cam, double range) {
            vpFeatureSphereSO3 s;
            s.buildFrom(vpImagePoint(toFinite(v, "v"), toFinite(u, "u")), cam, range);
            return s;
          },
          py::arg("u"), py::arg("v"), py::arg("cam"), py::arg("range"),
          "Feature of the pixel (u, v) = (column, row) seen with the intrinsics cam, with a range (m, > 0).")
      .def(
          "build_from_point", [](vpFeatureSphereSO3 &s, const py::object &P_c) { s = fromPoint(P_c); }, py::arg("P_c"),
          "In place: see from_point().")
      .def(
          "build_from_bearing", [](vpFeatureSphereSO3 &s, const py::object &n, double r) { s = fromBearing(n, r); },
          py::arg("bearing"), py::arg("range"), "In place: see from_bearing().")
      .def(
          "build_from_sphere", [](vpFeatureSphereSO3 &s, const vpSphereSO3 &q, double r) { s.buildFrom(q, r); },
          py::arg("q"), py::arg("range"), "In place, from a SphereSO3 element and a range (m, > 0).")
      .def_property_readonly("bearing", numpyOf(&vpFeatureSphereSO3::getBearing), "Unit bearing n (3, camera frame).")
      .def_property_readonly("range", &vpFeatureSphereSO3::getRange, "Range r, m.")
      .def_property_readonly("sphere_element", &vpFeatureSphereSO3::getSphereElement, "The SO(3) element q.")
      .def_property_readonly(
          "s", [](const vpFeatureSphereSO3 &s) { return toNumpy(s.get_s()); },
          "Feature vector (3): tangent chart coordinates of the bearing at the identity, and the range.")
      .def(
          "boxplus",
          [](const vpFeatureSphereSO3 &s, const py::object &a) {
            vpFeatureSphereSO3 out;
            out.buildFrom(s.getSphereElement().boxplus(toColVector(a, "a", 2)), s.getRange());
            return out;
          },
          py::arg("a"), "New feature with the bearing moved along the tangent 2-vector a (rad), same range.")
      .def(
          "boxminus",
          [](const vpFeatureSphereSO3 &s, const vpFeatureSphereSO3 &s2) {
            return toNumpy(s.getSphereElement().boxminus(s2.getSphereElement()));
          },
          py::arg("other"), "Tangent 2-vector at other's bearing that reaches this one: other.boxplus(it) = self.")
      .def(
          "error",
          [](vpFeatureSphereSO3 &s, const vpFeatureSphereSO3 &s_star, unsigned int select) {
            return toNumpy(s.error(s_star, select));
          },
          py::arg("s_star"), py::arg("select") = static_cast<unsigned int>(vpBasicFeature::FEATURE_ALL),
          "Error e = (-(q* [-] q), r - r*) in the tangent plane of the current bearing, rows picked by select (bit "
          "mask of SELECT_TANGENT1, SELECT_TANGENT2, SELECT_RANGE).")
      .def(
          "interaction", [](vpFeatureSphereSO3 &s, unsigned int select) { return toNumpy(s.interaction(select)); },
          py::arg("select") = static_cast<unsigned int>(vpBasicFeature::FEATURE_ALL),
          "Interaction matrix L (rows picked by select, 6 columns (v_c, w_c)): de/dt = L v for a static point and "
          "the camera twist v in the camera frame.")
      .def("__repr__", [](const py::object &self) {
        return reprOf(self, {"bearing", "range"});
      });

  m.attr("SELECT_TANGENT1") = vpFeatureSphereSO3::selectTangent1();
  m.attr("SELECT_TANGENT2") = vpFeatureSphereSO3::selectTangent2();
  m.attr("SELECT_TANGENT") = vpFeatureSphereSO3::selectTangent();
  m.attr("SELECT_RANGE") = vpFeatureSphereSO3::selectRange();
}
} // namespace vispnmpc_py
