/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/quadrotor/vpQuadrotorAttitudeLoop.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

vpColVector vpQuadrotorAttitudeLoop(const vpRotationMatrix &wRb, const vpColVector &a_W, double yawRate,
                                    const vpQuadrotorAttitudeLoopGains &gains)
{
  using Vec3 = Eigen::Vector3d;
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(wRb.data);

  // Desired specific force with a tilt limit, collective thrust along z_B.
  Vec3 f = Vec3(a_W[0], a_W[1], a_W[2]) + Vec3(0.0, 0.0, gains.gravity);
  f.z() = std::max(f.z(), 0.3 * gains.gravity);
  const double fh = std::hypot(f.x(), f.y()), fhMax = f.z() * std::tan(gains.maxTilt);
  if (fh > fhMax) {
    f.x() *= fhMax / fh;
    f.y() *= fhMax / fh;
  }
  const Vec3 zB = R.col(2), zd = f.normalized();
  const double c = std::max(0.0, std::min(gains.maxThrust, f.dot(zB)));

  // Reduced attitude: rotate z_B onto z_d; the yaw rate about z_W added.
  const Vec3 axis = zB.cross(zd);
  const double s = axis.norm(), angle = std::atan2(s, zB.dot(zd));
  Vec3 wB = Vec3::Zero();
  if (s > 1e-9)
    wB = gains.attitudeGain * angle * (R.transpose() * axis / s);
  wB += yawRate * R.transpose().col(2);
  for (int i = 0; i < 2; ++i)
    wB[i] = std::max(-gains.maxRateXY, std::min(gains.maxRateXY, wB[i]));
  wB[2] = std::max(-gains.maxRateZ, std::min(gains.maxRateZ, wB[2]));

  vpColVector u(4);
  u[0] = c;
  u[1] = wB.x();
  u[2] = wB.y();
  u[3] = wB.z();
  return u;
}
