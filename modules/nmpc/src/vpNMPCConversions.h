/*
 * Internal (not installed): the conversions between the ViSP types of the public API and the Eigen types of the
 * solvers, with the checks every setter applies (vpServoException naming the class that was called).
 */
#ifndef VP_NMPC_CONVERSIONS_INTERNAL_H
#define VP_NMPC_CONVERSIONS_INTERNAL_H

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/vs/vpServoException.h>

#include <Eigen/Dense>

#include <cmath>

namespace vpNMPCInternal {
//! v (3 elements, finite, norm at most maxNorm) as an Eigen vector; otherwise throws "who: name ...".
inline Eigen::Vector3d toVec3(const vpColVector &v, const char *who, const char *name, double maxNorm)
{
  if (v.size() != 3)
    throw vpServoException(vpServoException::servoError, "%s: %s must have 3 elements", who, name);
  const Eigen::Vector3d e(v[0], v[1], v[2]);
  if (!e.allFinite())
    throw vpServoException(vpServoException::servoError, "%s: %s must be finite", who, name);
  if (e.norm() > maxNorm)
    throw vpServoException(vpServoException::servoError, "%s: |%s| must not exceed %g", who, name, maxNorm);
  return e;
}

//! q (finite, unit within 1e-3) as a normalised Eigen quaternion; otherwise throws "who: name ...".
inline Eigen::Quaterniond toQuat(const vpQuaternionVector &q, const char *who, const char *name)
{
  const Eigen::Quaterniond e(q.w(), q.x(), q.y(), q.z());
  if (!e.coeffs().allFinite())
    throw vpServoException(vpServoException::servoError, "%s: %s must be finite", who, name);
  if (std::abs(e.norm() - 1.0) > 1e-3)
    throw vpServoException(vpServoException::servoError, "%s: %s must be a unit quaternion (|q| = %g)", who, name,
                           e.norm());
  return e.normalized();
}

//! An Eigen vector as a vpColVector.
template <class V> vpColVector toVp(const Eigen::MatrixBase<V> &v)
{
  vpColVector c(static_cast<unsigned int>(v.size()));
  for (unsigned int i = 0; i < c.size(); ++i)
    c[i] = v[static_cast<Eigen::Index>(i)];
  return c;
}

//! The rows x cols values X (row major) as a vpMatrix.
inline vpMatrix toVpMatrix(const double *X, unsigned int rows, unsigned int cols)
{
  vpMatrix M(rows, cols);
  for (unsigned int k = 0; k < rows; ++k)
    for (unsigned int j = 0; j < cols; ++j)
      M[k][j] = X[cols * static_cast<size_t>(k) + j];
  return M;
}

//! Tilt angle of the attitude R_WB: atan2(|(R e_z)_xy|, (R e_z)_z).
inline double tiltOf(const Eigen::Matrix3d &R)
{
  return std::atan2(std::hypot(R(0, 2), R(1, 2)), R(2, 2));
}
} // namespace vpNMPCInternal
#endif
