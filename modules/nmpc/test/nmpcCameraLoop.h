/*
 * Eye-in-hand closed loop on vpSimulatorCamera for the tests and benchmarks of vpServoNMPCCamera: four points (ViSP's
 * 0.2 m square target) servoed from an initial pose to the pose 1 m in front of the target, by vpServoNMPCCamera or
 * by the classical vpServo with vpFeatureSphereSO3 or vpFeaturePoint (lambda 0.5, current interaction matrix). The
 * simulator saturates the twist to the same limits for every controller; the metrics are those of the example
 * servoSimuSphereSO3FourPointsNMPCCamVelocity.
 */
#ifndef NMPC_CAMERA_LOOP_H
#define NMPC_CAMERA_LOOP_H

#include <visp3/common_app/vpFourPointsServo.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/nmpc/vpServoNMPCCamera.h>
#include <visp3/robot/vpRobot.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/sphere/vpFeatureBuilderSphereSO3.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

inline double camLoopThreadCpuMs()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

enum class camLoopController
{
  Nmpc,
  Sphere,
  Point
};

inline const char *camLoopName(camLoopController c)
{
  return c == camLoopController::Nmpc ? "nmpc" : (c == camLoopController::Sphere ? "sphere" : "point");
}

/*!
  Initial pose of the target in the camera frame, c0Mo: translation (m) and rotation (deg, vpRxyzVector order); and
  the desired pose cdMo, the target fronto-parallel at (dx, dy, dz) (default: centred, 1 m ahead).
*/
struct camLoopPose
{
  const char *name;
  double tx, ty, tz, rx, ry, rz;
  double dx = 0.0, dy = 0.0, dz = 1.0;
  vpHomogeneousMatrix cMo() const
  {
    return vpHomogeneousMatrix(vpTranslationVector(tx, ty, tz),
                               vpRotationMatrix(vpRxyzVector(vpMath::rad(rx), vpMath::rad(ry), vpMath::rad(rz))));
  }
  vpHomogeneousMatrix cdMo() const { return vpHomogeneousMatrix(dx, dy, dz, 0.0, 0.0, 0.0); }
};

struct camLoopOptions
{
  double dt = 0.04;
  double lambda = 0.5; //!< classical controllers
  double tol = 1e-4;   //!< convergence on the norm of the vpFeatureSphereSO3 task error (every controller)
  int maxIter = 1500;  //!< 60 s
  double vMax = 0.5, wMax = 1.0;
  double uMin = 10, uMax = 630, vMin = 10, vMax_px = 470; //!< image bound, pixels
  vpServoNMPCCameraConfig nmpc;                           //!< NMPC configuration (bound and limits set from above)
};

struct camLoopResult
{
  bool converged = false;
  int iterations = 0;
  double finalError = 0;
  double maxRetreat = 0;      //!< largest displacement backwards along the initial optical axis, m
  double minDistance = 1e9;   //!< smallest distance camera centre - target centre, m
  double minPointRange = 1e9; //!< smallest distance camera centre - any point, m
  double inBoundFraction = 0; //!< fraction of the steps (incl. the initial one) with every point inside the bound
  bool alwaysInBound = true;
  double worstBoundExcess = 0; //!< largest distance of a point outside the bound, pixels (0 if always inside)
  double maxTwistRatio = 0;    //!< max over steps and axes of |v_j| / limit_j of the applied twist
  double maxTranslation = 0, maxRotation = 0; //!< largest applied |v_j| (m/s), |w_j| (rad/s)
  int nmpcFallbacks = 0;
  int imageBoundActiveSteps = 0; //!< NMPC: steps whose plan has a non-zero image-bound cost
  int distanceActiveSteps = 0;   //!< NMPC: steps whose plan has a non-zero distance cost
  std::vector<double> solveMs;   //!< NMPC: wall time of each computeControlLaw(), ms
  std::vector<double> cpuMs;     //!< NMPC: thread CPU time of each computeControlLaw(), ms
  std::vector<int> iterationsLM; //!< NMPC: Ceres iterations of each solve
  //! per step: pixel coordinates of the 4 points (u0, v0, ..., u3, v3), NaN behind the camera
  std::vector<std::vector<double>> pixels;
};

inline std::vector<vpPoint> camLoopTarget()
{
  return vpFourPointsTarget();
}

//! Camera parameters of the loop (640x480, f = 600 px).
inline vpCameraParameters camLoopCamera()
{
  return vpFourPointsCamera();
}

inline camLoopResult camLoopRun(camLoopController ctrl, const vpHomogeneousMatrix &c0Mo, const camLoopOptions &o,
                                bool keepPixels = false,
                                const vpHomogeneousMatrix &cdMo = vpHomogeneousMatrix(0.0, 0.0, 1.0, 0.0, 0.0, 0.0))
{
  const vpCameraParameters cam = camLoopCamera();
  const std::vector<vpPoint> target = camLoopTarget();
  const size_t n = target.size();
  std::vector<vpPoint> P = target;
  std::vector<vpFeatureSphereSO3> s(n), sd(n);
  std::vector<vpFeaturePoint> p(n), pd(n);
  // The reference task: its error is the convergence measure of every controller.
  vpServo ref;
  ref.setServo(vpServo::EYEINHAND_CAMERA);
  ref.setInteractionMatrixType(vpServo::CURRENT);
  ref.setLambda(o.lambda);
  vpServo classical;
  classical.setServo(vpServo::EYEINHAND_CAMERA);
  classical.setInteractionMatrixType(vpServo::CURRENT);
  classical.setLambda(o.lambda);
  vpServoNMPCCameraConfig cfg = o.nmpc;
  cfg.dt = o.dt;
  cfg.cam = cam;
  cfg.boundUMin = o.uMin;
  cfg.boundUMax = o.uMax;
  cfg.boundVMin = o.vMin;
  cfg.boundVMax = o.vMax_px;
  cfg.twistMax = vpColVector({o.vMax, o.vMax, o.vMax, o.wMax, o.wMax, o.wMax});
  vpServoNMPCCamera nmpc(cfg);
  for (size_t i = 0; i < n; ++i) {
    P[i].track(cdMo);
    vpFeatureBuilderSphereSO3::create(sd[i], P[i]);
    vpFeatureBuilder::create(pd[i], P[i]);
    P[i].track(c0Mo);
    vpFeatureBuilderSphereSO3::create(s[i], P[i]);
    vpFeatureBuilder::create(p[i], P[i]);
    ref.addFeature(s[i], sd[i]);
    if (ctrl == camLoopController::Sphere)
      classical.addFeature(s[i], sd[i]);
    else if (ctrl == camLoopController::Point)
      classical.addFeature(p[i], pd[i]);
    else
      nmpc.addFeature(s[i], sd[i]);
  }
  vpSimulatorCamera robot;
  robot.setSamplingTime(o.dt);
  robot.setMaxTranslationVelocity(o.vMax);
  robot.setMaxRotationVelocity(o.wMax);
  robot.setPosition(c0Mo.inverse()); // world = target frame
  vpColVector vLim(6);
  for (unsigned int j = 0; j < 6; ++j)
    vLim[j] = j < 3 ? o.vMax : o.wMax;

  camLoopResult res;
  int inBound = 0, steps = 0;
  for (int it = 0; it <= o.maxIter; ++it) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse();
    bool allIn = true;
    std::vector<double> px(2 * n, std::numeric_limits<double>::quiet_NaN());
    for (size_t i = 0; i < n; ++i) {
      P[i].track(cMo);
      vpFeatureBuilderSphereSO3::create(s[i], P[i]);
      vpFeatureBuilder::create(p[i], P[i]);
      res.minPointRange = std::min(res.minPointRange, vpFourPointsRange(P[i]));
      if (P[i].get_Z() <= 0) {
        allIn = false;
        res.worstBoundExcess = std::numeric_limits<double>::infinity();
        continue;
      }
      double u = 0, v = 0;
      vpMeterPixelConversion::convertPoint(cam, P[i].get_x(), P[i].get_y(), u, v);
      px[2 * i] = u;
      px[2 * i + 1] = v;
      const double ex = std::max({o.uMin - u, u - o.uMax, o.vMin - v, v - o.vMax_px, 0.0});
      if (ex > 0) {
        allIn = false;
        res.worstBoundExcess = std::max(res.worstBoundExcess, ex);
      }
    }
    ++steps;
    inBound += allIn ? 1 : 0;
    res.alwaysInBound = res.alwaysInBound && allIn;
    if (keepPixels)
      res.pixels.push_back(px);
    ref.computeControlLaw();
    const double err = ref.getError().frobeniusNorm();
    const vpHomogeneousMatrix c0Mc = c0Mo * cMo.inverse();
    res.maxRetreat = std::max(res.maxRetreat, -c0Mc[2][3]);
    res.minDistance = std::min(res.minDistance, cMo.getTranslationVector().frobeniusNorm());
    if (vpFourPointsStepEnds(res, it, err, o.tol))
      break;
    vpColVector v;
    if (ctrl == camLoopController::Nmpc) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = camLoopThreadCpuMs();
      v = nmpc.computeControlLaw();
      res.cpuMs.push_back(camLoopThreadCpuMs() - c0);
      res.solveMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      res.iterationsLM.push_back(nmpc.getLastSolveSummary().iterations);
      const vpServoNMPCSummary &sum = nmpc.getLastSolveSummary();
      if (sum.status == vpServoNMPCSummary::STATUS_FALLBACK)
        ++res.nmpcFallbacks;
      res.imageBoundActiveSteps += sum.termCost("image_bound") > 0 ? 1 : 0;
      res.distanceActiveSteps += sum.termCost("distance") > 0 ? 1 : 0;
    } else {
      v = classical.computeControlLaw();
    }
    const vpColVector vApplied = vpRobot::saturateVelocities(v, vLim, false);
    for (unsigned int j = 0; j < 6; ++j) {
      res.maxTwistRatio = std::max(res.maxTwistRatio, std::fabs(v[j]) / vLim[j]);
      if (j < 3)
        res.maxTranslation = std::max(res.maxTranslation, std::fabs(vApplied[j]));
      else
        res.maxRotation = std::max(res.maxRotation, std::fabs(vApplied[j]));
    }
    robot.setVelocity(vpRobot::CAMERA_FRAME, vApplied); // saturated here: the simulator would print each time
  }
  res.maxRetreat = std::max(0.0, res.maxRetreat);
  res.inBoundFraction = steps > 0 ? static_cast<double>(inBound) / steps : 0.0;
  ref.kill();
  classical.kill();
  return res;
}

//! The hard initial poses of the comparison (doc/nmpc_camera.md): rotations about the optical axis up to 180 deg,
//! large lateral offsets that put points near the image border, close approaches, tilted views.
inline std::vector<camLoopPose> camLoopHardPoses()
{
  return {
      {"rot150", 0.0, 0.0, 1.0, 0.0, 0.0, 150.0},
      {"rot180", 0.0, 0.0, 1.0, 0.0, 0.0, 180.0},
      {"rot-175", 0.0, 0.0, 1.0, 0.0, 0.0, -175.0},
      {"lateral-x", 0.45, 0.0, 1.2, 0.0, 0.0, 0.0},
      {"lateral-rot90", 0.35, 0.25, 1.1, 0.0, 0.0, 90.0},
      {"lateral-rot170", 0.15, 0.1, 1.0, 0.0, 0.0, 170.0},
      {"lateral-rot-120", -0.4, 0.2, 1.0, 0.0, 15.0, -120.0},
      {"close-rot120", 0.0, 0.0, 0.4, 0.0, 0.0, 120.0},
      {"close-rot170", 0.0, 0.0, 0.33, 0.0, 0.0, 170.0},
      {"close-rot90", 0.0, 0.0, 0.33, 0.0, 0.0, 90.0},
      {"tilted-rot45", 0.2, -0.1, 1.0, 20.0, -25.0, 45.0},
      {"far-rot170", 0.0, 0.0, 2.5, 0.0, 0.0, 170.0},
      // off-centre goal (points up to 260 px right of the image centre), rotated about the target's centre
      {"offcentre-rot170", 0.3, 0.1, 1.0, 0.0, 0.0, 170.0, 0.3, 0.1, 1.0},
      {"offcentre-rot-150", -0.3, 0.0, 1.0, 0.0, 0.0, -150.0, -0.3, 0.0, 1.0},
  };
}

//! camLoopRun() from pose.cMo() to pose.cdMo().
inline camLoopResult camLoopRun(camLoopController ctrl, const camLoopPose &pose, const camLoopOptions &o,
                                bool keepPixels = false)
{
  return camLoopRun(ctrl, pose.cMo(), o, keepPixels, pose.cdMo());
}

#endif
