/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/sphere/vpSphereSO3.h>

#include <cmath>
#include <ostream>

#include <Eigen/Geometry>

#include <visp3/core/vpException.h>
#include <visp3/core/vpPixelMeterConversion.h>

namespace {
Eigen::Quaterniond toEigen(const std::array<double, 4> &q)
{
  return Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
}

std::array<double, 4> fromEigen(const Eigen::Quaterniond &q)
{
  return {q.x(), q.y(), q.z(), q.w()};
}

// Unit quaternion from (x, y, z, w); throws on zero / non-finite, canonical sign w >= 0 is not imposed (q ~ -q).
std::array<double, 4> normalised(double x, double y, double z, double w)
{
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || !std::isfinite(w)) {
    throw vpException(vpException::badValue, "vpSphereSO3: non-finite quaternion");
  }
  const double nrm = std::sqrt(x * x + y * y + z * z + w * w);
  if (!(nrm > 1e-12)) {
    throw vpException(vpException::badValue, "vpSphereSO3: zero-norm quaternion");
  }
  return {x / nrm, y / nrm, z / nrm, w / nrm};
}

// Exp of a rotation vector, accurate near zero (Eigen's AngleAxis handles the small angle through sin/cos).
Eigen::Quaterniond expSO3(const Eigen::Vector3d &w)
{
  const double angle = w.stableNorm(); // finite for any finite w (plain norm() overflows above ~1e154)
  if (angle < 1e-12) {
    // First order: q = (1, w/2), normalised.
    Eigen::Quaterniond q(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z());
    return q.normalized();
  }
  // Same rotation with the angle wrapped to [0, 4pi): keeps sin/cos accurate for huge angles.
  return Eigen::Quaterniond(Eigen::AngleAxisd(std::fmod(angle, 4.0 * M_PI), w / angle));
}

// Minimal rotation vector turning unit a onto unit b (doc/sphere_so3.md). For antipodal input the axis is
// `fallback`, which must be a unit vector orthogonal to a.
Eigen::Vector3d thetaTo(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Eigen::Vector3d &fallback)
{
  Eigen::Vector3d c = a.cross(b);
  c -= c.dot(a) * a; // keep the axis in a's tangent plane despite rounding
  const double s = c.norm();
  const double d = a.dot(b);
  if (s < 1e-15) {
    if (d > 0.0) {
      return c; // angle ~ s, the rotation vector is c to first order (zero for equal bearings)
    }
    return M_PI * fallback;
  }
  return (std::atan2(s, d) / s) * c;
}

vpColVector toVp(const Eigen::Vector3d &v)
{
  vpColVector r(3);
  r[0] = v.x();
  r[1] = v.y();
  r[2] = v.z();
  return r;
}
} // namespace

vpSphereSO3::vpSphereSO3() : m_q{0.0, 0.0, 0.0, 1.0} {}

vpSphereSO3::vpSphereSO3(const vpQuaternionVector &q) : m_q(normalised(q.x(), q.y(), q.z(), q.w())) {}

vpSphereSO3::vpSphereSO3(const vpRotationMatrix &R) : m_q{0.0, 0.0, 0.0, 1.0}
{
  for (unsigned int i = 0; i < 3; ++i) {
    for (unsigned int j = 0; j < 3; ++j) {
      if (!std::isfinite(R[i][j])) {
        throw vpException(vpException::badValue, "vpSphereSO3: non-finite rotation matrix");
      }
    }
  }
  Eigen::Matrix3d M;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      M(i, j) = R[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)];
    }
  }
  const Eigen::Quaterniond q(M);
  m_q = normalised(q.x(), q.y(), q.z(), q.w());
}

vpSphereSO3 vpSphereSO3::fromBearing(const vpColVector &n)
{
  if (n.size() != 3) {
    throw vpException(vpException::dimensionError, "vpSphereSO3::fromBearing: bearing must have 3 entries");
  }
  if (!std::isfinite(n[0]) || !std::isfinite(n[1]) || !std::isfinite(n[2])) {
    throw vpException(vpException::badValue, "vpSphereSO3::fromBearing: non-finite bearing");
  }
  const double nrm = std::hypot(n[0], n[1], n[2]); // no overflow for large entries
  if (!(nrm > 1e-12) || !std::isfinite(nrm)) {
    throw vpException(vpException::badValue, "vpSphereSO3::fromBearing: zero bearing");
  }
  const Eigen::Vector3d u(n[0] / nrm, n[1] / nrm, n[2] / nrm);
  // Minimal rotation from e_z: axis e_z x u = (-u_y, u_x, 0), angle atan2(|e_z x u|, u_z).
  const double s = std::hypot(u.x(), u.y());
  Eigen::Vector3d axis(1.0, 0.0, 0.0); // the documented choice for u = -e_z (and irrelevant for u = e_z)
  if (s > 0.0) {
    axis = Eigen::Vector3d(-u.y() / s, u.x() / s, 0.0);
  }
  const double angle = std::atan2(s, u.z());
  vpSphereSO3 out;
  out.m_q = fromEigen(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)).normalized());
  return out;
}

vpSphereSO3 vpSphereSO3::fromImagePoint(double x, double y)
{
  if (!std::isfinite(x) || !std::isfinite(y)) {
    throw vpException(vpException::badValue, "vpSphereSO3::fromImagePoint: non-finite image point");
  }
  vpColVector n(3);
  n[0] = x;
  n[1] = y;
  n[2] = 1.0;
  return fromBearing(n);
}

vpSphereSO3 vpSphereSO3::fromPixel(const vpImagePoint &ip, const vpCameraParameters &cam)
{
  if (!std::isfinite(ip.get_u()) || !std::isfinite(ip.get_v()) || !std::isfinite(cam.get_px()) ||
      !std::isfinite(cam.get_py()) || !std::isfinite(cam.get_u0()) || !std::isfinite(cam.get_v0()) ||
      cam.get_px() == 0.0 || cam.get_py() == 0.0) {
    throw vpException(vpException::badValue, "vpSphereSO3::fromPixel: non-finite pixel or camera parameters");
  }
  double x = 0.0, y = 0.0;
  vpPixelMeterConversion::convertPoint(cam, ip, x, y);
  return fromImagePoint(x, y);
}

vpColVector vpSphereSO3::bearing() const
{
  return toVp(toEigen(m_q) * Eigen::Vector3d::UnitZ());
}

vpMatrix vpSphereSO3::tangentBasis() const
{
  const Eigen::Matrix3d C = toEigen(m_q).toRotationMatrix();
  vpMatrix N(3, 2);
  for (unsigned int i = 0; i < 3; ++i) {
    N[i][0] = C(static_cast<int>(i), 0);
    N[i][1] = C(static_cast<int>(i), 1);
  }
  return N;
}

vpRotationMatrix vpSphereSO3::rotation() const
{
  return vpRotationMatrix(vpQuaternionVector(m_q[0], m_q[1], m_q[2], m_q[3]));
}

vpQuaternionVector vpSphereSO3::quaternion() const
{
  return vpQuaternionVector(m_q[0], m_q[1], m_q[2], m_q[3]);
}

vpSphereSO3 vpSphereSO3::boxplus(const vpColVector &a) const
{
  if (a.size() != 2) {
    throw vpException(vpException::dimensionError, "vpSphereSO3::boxplus: tangent vector must have 2 entries");
  }
  if (!std::isfinite(a[0]) || !std::isfinite(a[1])) {
    throw vpException(vpException::badValue, "vpSphereSO3::boxplus: non-finite tangent vector");
  }
  const Eigen::Quaterniond q = toEigen(m_q);
  const Eigen::Matrix3d C = q.toRotationMatrix();
  const Eigen::Vector3d w = C.col(0) * a[0] + C.col(1) * a[1];
  vpSphereSO3 out;
  out.m_q = fromEigen((expSO3(w) * q).normalized());
  return out;
}

vpColVector vpSphereSO3::boxminus(const vpSphereSO3 &q2) const
{
  const Eigen::Matrix3d C2 = toEigen(q2.m_q).toRotationMatrix();
  const Eigen::Vector3d n1 = toEigen(m_q) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d theta = thetaTo(C2.col(2), n1, C2.col(0));
  vpColVector a(2);
  a[0] = C2.col(0).dot(theta);
  a[1] = C2.col(1).dot(theta);
  return a;
}

vpMatrix vpSphereSO3::bearingJacobian() const
{
  const Eigen::Matrix3d C = toEigen(m_q).toRotationMatrix();
  vpMatrix J(3, 2);
  for (unsigned int i = 0; i < 3; ++i) {
    J[i][0] = -C(static_cast<int>(i), 1);
    J[i][1] = C(static_cast<int>(i), 0);
  }
  return J;
}

double vpSphereSO3::angleTo(const vpSphereSO3 &q2) const
{
  const Eigen::Vector3d n1 = toEigen(m_q) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d n2 = toEigen(q2.m_q) * Eigen::Vector3d::UnitZ();
  return std::atan2(n1.cross(n2).norm(), n1.dot(n2));
}

std::ostream &operator<<(std::ostream &os, const vpSphereSO3 &q)
{
  const vpColVector n = q.bearing();
  os << "q (x y z w) = (" << q.m_q[0] << ", " << q.m_q[1] << ", " << q.m_q[2] << ", " << q.m_q[3] << "), n = (" << n[0]
     << ", " << n[1] << ", " << n[2] << ")";
  return os;
}
