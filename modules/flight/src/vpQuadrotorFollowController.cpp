/*
 * ViSP-NMPC: the cascaded follow controller (position -> velocity -> attitude and thrust). GPL-2.0-or-later.
 */
#include <visp3/flight/vpQuadrotorFollowController.h>

#include "vpControllerEstimator.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include <visp3/core/vpException.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/quadrotor/vpOptionCheck.h>
#include <visp3/quadrotor/vpQuadrotorAttitudeLoop.h>

namespace {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

const char *const kOwner = "vpQuadrotorFollowOptions";

Vec3 toEigen(const vpColVector &v)
{
  return Vec3(v[0], v[1], v[2]);
}

double clamp(double x, double lim)
{
  return std::max(-lim, std::min(lim, x));
}
} // namespace

void vpQuadrotorFollowOptions::validate() const
{
  const double M = 1e6;
  vpCheckOptionValue(kOwner, "positionGain", "follow_kp", positionGain, 0, M, true);
  vpCheckOptionValue(kOwner, "maxApproachSpeed", "follow_max_speed", maxApproachSpeed, 0, 100, true);
  vpCheckOptionValue(kOwner, "velocityGain", "follow_kv", velocityGain, 0, M, true);
  vpCheckOptionValue(kOwner, "accelerationFeedForward", "follow_ka", accelerationFeedForward, 0, 1);
  vpCheckOptionValue(kOwner, "maxTilt", "follow_max_tilt_deg", maxTilt, 0, 80.0 * (M_PI / 180.0), true);
  vpCheckOptionValue(kOwner, "attitudeGain", "follow_katt", attitudeGain, 0, M, true);
  vpCheckOptionValue(kOwner, "yawGain", "follow_kyaw", yawGain, 0, M, true);
  vpCheckOptionValue(kOwner, "holdTimeout", "follow_hold", holdTimeout, 0, 100);
  vpCheckOptionValue(kOwner, "maxVelocityStd", "follow_max_vstd", maxVelocityStd, 0, 100, true);
}

vpQuadrotorFollowController::vpQuadrotorFollowController(const vpQuadrotorScenario &sc,
                                                         const vpQuadrotorFollowOptions &options)
    : vpQuadrotorFollowController(sc, options, vpQuadrotorNMPCController::makeEstimatorConfig(sc))
{
}

vpQuadrotorFollowController::vpQuadrotorFollowController(const vpQuadrotorScenario &sc,
                                                         const vpQuadrotorFollowOptions &options,
                                                         const vpTargetMotionEstimatorConfig &estimator)
    : m_options((options.validate(), options)), m_estimator(estimator),
      m_latencySteps(sc.options().camera.latencySteps), m_dt(sc.dt()), m_standoff(0.0),
      m_thrustMax(sc.options().simulation.thrustMax), m_rateXYMax(sc.options().simulation.rateXYMax),
      m_rateZMax(sc.options().simulation.rateZMax), m_gravity(sc.vehicleParameters().gravity), m_vRef_W(3, 0.0)
{
  sc.validate();
  vpCheckEstimatorLatency("vpQuadrotorFollowController", m_latencySteps, estimator.maxLatencySteps);
  m_standoff = sc.rStar() + sc.makeCamera().get_bMc().getTranslationVector()[0];
}

void vpQuadrotorFollowController::reset()
{
  m_estimator.reset();
  m_vRef_W = 0.0;
  m_yawRateRef = 0.0;
  m_lastOk = false;
}

vpColVector vpQuadrotorFollowController::computeCommand(const vpQuadrotorObservation &obs, double t)
{
  const vpQuaternionVector q = vpCheckedAttitude("vpQuadrotorFollowController", obs, t);
  const Mat3 R = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  const Vec3 v_W = toEigen(obs.v_W);

  vpFuseObservation(m_estimator, obs, q, m_latencySteps);

  const bool following = m_estimator.isInitialised() && m_estimator.isTrustworthy() &&
                         m_estimator.getStepsSinceUpdate() * m_dt <= m_options.holdTimeout;
  Vec3 a = -m_options.velocityGain * v_W; // brake to hover
  Vec3 vRef = Vec3::Zero();
  double yawRate = 0.0;
  if (following) {
    const Vec3 p = toEigen(m_estimator.getRelativePosition());
    // The target's motion only once its velocity is known well enough (as the NMPC uses the prediction).
    const bool motionKnown = m_estimator.getVelocityStd() <= m_options.maxVelocityStd;
    const Vec3 vT = motionKnown ? toEigen(m_estimator.getTargetVelocity()) : Vec3::Zero();
    const Vec3 aT = motionKnown ? toEigen(m_estimator.getTargetAcceleration()) : Vec3::Zero();
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    const double ph2 = p.x() * p.x() + p.y() * p.y();
    const double psiT = ph2 > 1e-6 ? std::atan2(p.y(), p.x()) : yaw;
    const Vec3 pStar(m_standoff * std::cos(psiT), m_standoff * std::sin(psiT), 0.0);
    Vec3 vApproach = m_options.positionGain * (p - pStar);
    const double sp = vApproach.norm();
    if (sp > m_options.maxApproachSpeed)
      vApproach *= m_options.maxApproachSpeed / sp;
    vRef = vT + vApproach;
    a = m_options.velocityGain * (vRef - v_W) + m_options.accelerationFeedForward * aT;
    const Vec3 vRel = vT - v_W;
    const double bearingRate = ph2 > 1e-6 ? (p.x() * vRel.y() - p.y() * vRel.x()) / ph2 : 0.0;
    const double yawError = std::remainder(psiT - yaw, 2.0 * M_PI);
    yawRate = clamp(m_options.yawGain * yawError + bearingRate, m_rateZMax);
  }
  if (!a.allFinite() || !std::isfinite(yawRate)) { // cannot happen with a finite estimate; never a NaN command
    a = -m_options.velocityGain * v_W;
    vRef.setZero();
    yawRate = 0.0;
  }

  // Thrust and attitude: the loop of the IBVS baseline.
  vpRotationMatrix wRb;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(wRb.data) = R;
  const vpColVector u = vpQuadrotorAttitudeLoop(
      wRb, vpColVector({a.x(), a.y(), a.z()}), yawRate,
      {m_gravity, m_options.maxTilt, m_thrustMax, m_options.attitudeGain, m_rateXYMax, m_rateZMax});

  for (unsigned int i = 0; i < 3; ++i)
    m_vRef_W[i] = vRef[i];
  m_yawRateRef = yawRate;
  m_lastOk = following && obs.measurementValid;
  return u;
}
