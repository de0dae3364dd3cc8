/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpFourPointsServo.h
  \brief The scene and the bookkeeping of the simulated four-point eye-in-hand servo shared by the examples
  servoSimuSphereSO3FourPoints*CamVelocity and the camera NMPC's closed-loop tests and benchmarks (header only): the
  0.2 m square target, the 640x480 camera, one trajectory sample per step (pixels of the points, camera position,
  retreat, distance, task error), trajectory.csv, and the end-of-step test on the task error.

  \code
  const std::vector<vpPoint> target = vpFourPointsTarget();
  vpFourPointsSample smp = vpFourPointsSampleAt(it, dt, cMo, c0Mo);
  vpFourPointsPixel(cam, P[i], smp.u[i], smp.v[i]);
  smp.error = task.getError().frobeniusNorm();
  if (vpFourPointsStepEnds(res, it, smp.error, tol)) // res.iterations, res.finalError, res.converged
    break;
  \endcode
*/
#ifndef VP_FOUR_POINTS_SERVO_H
#define VP_FOUR_POINTS_SERVO_H

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <vector>

//! The four corners of the square target of half side L (m), in the target plane z = 0.
inline std::vector<vpPoint> vpFourPointsTarget(double L = 0.1)
{
  return {vpPoint(-L, -L, 0), vpPoint(L, -L, 0), vpPoint(L, L, 0), vpPoint(-L, L, 0)};
}

//! The camera of the four-point servo: 640x480, f = 600 px, principal point at the image centre.
inline vpCameraParameters vpFourPointsCamera()
{
  return vpCameraParameters(600.0, 600.0, 320.0, 240.0);
}

//! The scene of the four-point servo: the target, the desired and initial poses of the camera, the camera.
struct vpFourPointsScene
{
  std::vector<vpPoint> target; //!< vpFourPointsTarget(), the square of half side 0.1 m
  vpHomogeneousMatrix cdMo;    //!< desired pose: the target at \e depth on the optical axis
  vpHomogeneousMatrix c0Mo;    //!< initial pose: the same, rotated by \e rotationDeg about the optical axis
  vpCameraParameters cam;      //!< vpFourPointsCamera()
};

//! The scene with the target at \e depth [m], the initial pose rotated by \e rotationDeg about the optical axis.
inline vpFourPointsScene vpFourPointsSceneAt(double depth, double rotationDeg)
{
  return {vpFourPointsTarget(), vpHomogeneousMatrix(0.0, 0.0, depth, 0.0, 0.0, 0.0),
          vpHomogeneousMatrix(0.0, 0.0, depth, 0.0, 0.0, vpMath::rad(rotationDeg)), vpFourPointsCamera()};
}

//! One step of a four-point servo.
struct vpFourPointsSample
{
  int iter;
  double t;
  double u[4], v[4]; //!< pixels of the four points (NaN behind the camera)
  double cx, cy, cz; //!< camera centre in the target frame
  double retreat;    //!< displacement backwards along the initial optical axis (>= 0), m
  double distance;   //!< camera centre to target centre, m
  double error;      //!< norm of the task error
};

//! The sample of step it (time it dt) with the camera at cMo, started at c0Mo: the pose fields; pixels NaN, error 0.
inline vpFourPointsSample vpFourPointsSampleAt(int it, double dt, const vpHomogeneousMatrix &cMo,
                                               const vpHomogeneousMatrix &c0Mo)
{
  vpFourPointsSample smp{};
  smp.iter = it;
  smp.t = it * dt;
  std::fill(smp.u, smp.u + 4, std::numeric_limits<double>::quiet_NaN());
  std::fill(smp.v, smp.v + 4, std::numeric_limits<double>::quiet_NaN());
  const vpHomogeneousMatrix oMc = cMo.inverse();
  const vpHomogeneousMatrix c0Mc = c0Mo * oMc;
  smp.cx = oMc[0][3];
  smp.cy = oMc[1][3];
  smp.cz = oMc[2][3];
  smp.retreat = std::max(0.0, -c0Mc[2][3]);
  smp.distance = cMo.getTranslationVector().frobeniusNorm();
  return smp;
}

//! Pixel (u, v) of the tracked point P; NaN when it is behind the camera. True when it is in front.
inline bool vpFourPointsPixel(const vpCameraParameters &cam, const vpPoint &P, double &u, double &v)
{
  u = v = std::numeric_limits<double>::quiet_NaN();
  if (!(P.get_Z() > 0.0))
    return false;
  vpMeterPixelConversion::convertPoint(cam, P.get_x(), P.get_y(), u, v);
  return true;
}

//! Distance [m] of the tracked point P from the camera centre.
inline double vpFourPointsRange(const vpPoint &P)
{
  return std::sqrt(P.get_X() * P.get_X() + P.get_Y() * P.get_Y() + P.get_Z() * P.get_Z());
}

//! The header of trajectory.csv: the run's name, then the fields of vpFourPointsSample.
inline void vpFourPointsWriteCsvHeader(std::ostream &os)
{
  os << std::setprecision(10);
  os << "feature,iter,t";
  for (int i = 0; i < 4; ++i)
    os << ",u" << i << ",v" << i;
  os << ",cam_x,cam_y,cam_z,retreat_m,distance_m,error\n";
}

//! The rows of trajectory.csv of the run called name.
inline void vpFourPointsWriteCsv(std::ostream &os, const char *name, const std::vector<vpFourPointsSample> &samples)
{
  for (const vpFourPointsSample &s : samples) {
    os << name << "," << s.iter << "," << s.t;
    for (int i = 0; i < 4; ++i)
      os << "," << s.u[i] << "," << s.v[i];
    os << "," << s.cx << "," << s.cy << "," << s.cz << "," << s.retreat << "," << s.distance << "," << s.error << "\n";
  }
}

//! Largest applied |v_j| of the translation (j < 3, m/s) and of the rotation (rad/s) so far, with the twist v.
inline void vpFourPointsTwistMaxima(const vpColVector &v, double &maxTranslation, double &maxRotation)
{
  for (unsigned int j = 0; j < 6; ++j) {
    if (j < 3)
      maxTranslation = std::max(maxTranslation, std::fabs(v[j]));
    else
      maxRotation = std::max(maxRotation, std::fabs(v[j]));
  }
}

/*!
  Records step it with task error err in res (res.iterations, res.finalError) and tells whether the loop ends: the
  error is not finite, or below tol (then res.converged).
*/
template <typename Result> bool vpFourPointsStepEnds(Result &res, int it, double err, double tol)
{
  res.iterations = it;
  res.finalError = err;
  if (!std::isfinite(err))
    return true;
  if (err < tol) {
    res.converged = true;
    return true;
  }
  return false;
}

/*!
  Records the sample \e smp of step \e it with task error \e err in \e res (res.samples, res.maxRetreat,
  res.minDistance, and vpFourPointsStepEnds()) and tells whether the loop ends.
*/
template <typename Result>
bool vpFourPointsRecordStep(Result &res, vpFourPointsSample smp, int it, double err, double tol)
{
  smp.error = err;
  res.samples.push_back(smp);
  res.maxRetreat = std::max(res.maxRetreat, smp.retreat);
  res.minDistance = std::min(res.minDistance, smp.distance);
  return vpFourPointsStepEnds(res, it, err, tol);
}

#endif
