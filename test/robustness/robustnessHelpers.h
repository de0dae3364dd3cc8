/*
 * Small helpers shared by the robustness tests (geometry built independently of the modules under test).
 */
#ifndef ROBUSTNESS_HELPERS_H
#define ROBUSTNESS_HELPERS_H

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>

#include <cmath>
#include <limits>

namespace robust {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// Front-looking camera of doc/design.md: columns are C's axes in B.
inline vpRotationMatrix R_BC()
{
  vpRotationMatrix R;
  const double m[3][3] = {{0, 0, 1}, {-1, 0, 0}, {0, -1, 0}};
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j)
      R[i][j] = m[i][j];
  return R;
}

inline vpColVector vec(double a, double b, double c)
{
  return vpColVector({a, b, c});
}

// Attitude R_WB from roll, pitch, yaw (ZYX).
inline vpQuaternionVector attitude(double roll, double pitch, double yaw)
{
  const vpRotationMatrix R = vpRotationMatrix(vpRxyzVector(0, 0, yaw)) * vpRotationMatrix(vpRxyzVector(0, pitch, 0)) *
                             vpRotationMatrix(vpRxyzVector(roll, 0, 0));
  return vpQuaternionVector(R);
}

// Bearing (camera frame) and range of a target at world position pT seen from a body at pB with attitude q_WB and the
// camera at p_BC in the body: the truth the feature propagation is compared with.
inline void trueFeature(const vpColVector &pT, const vpColVector &pB, const vpQuaternionVector &q_WB,
                        const vpColVector &p_BC, vpColVector &n_C, double &r)
{
  const vpRotationMatrix R_WB(q_WB);
  const vpColVector p_C = R_BC().t() * (R_WB.t() * (pT - pB) - p_BC);
  r = p_C.frobeniusNorm();
  n_C = p_C / r;
}

inline bool allFinite(const vpColVector &v)
{
  for (unsigned i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      return false;
  return true;
}

inline bool allFinite(const vpMatrix &M)
{
  for (unsigned i = 0; i < M.getRows(); ++i)
    for (unsigned j = 0; j < M.getCols(); ++j)
      if (!std::isfinite(M[i][j]))
        return false;
  return true;
}

// Bearing n = C(q) e_z of a feature stored as a quaternion (x, y, z, w).
inline vpColVector bearingOf(double x, double y, double z, double w)
{
  const vpRotationMatrix C(vpQuaternionVector(x, y, z, w));
  return vec(C[0][2], C[1][2], C[2][2]);
}
} // namespace robust

#endif
