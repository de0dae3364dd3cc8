#include <visp3/quadrotor/vpQuadrotorIbvsController.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include <visp3/core/vpException.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/quadrotor/vpQuadrotorAttitudeLoop.h>

namespace {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Mat3 toEigen(const vpRotationMatrix &R)
{
  Mat3 M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      M(i, j) = R[i][j];
  return M;
}

Mat3 frontCamera() // R_BC^0, the untilted front camera (doc/design.md, frames)
{
  Mat3 R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R;
}

bool finite3(const vpColVector &v)
{
  return v.size() == 3 && std::isfinite(v.sumSquare());
}
} // namespace

vpQuadrotorIbvsController::vpQuadrotorIbvsController(const vpHomogeneousMatrix &bMc, double rStar,
                                                     const vpQuadrotorIbvsGains &gains)
    : m_gains(gains), m_rStar(rStar), m_bRc(bMc.getRotationMatrix()), m_task(), m_s(), m_sStar(), m_sZ(), m_sZStar(),
      m_vRef_W(3, 0.0), m_yawRateRef(0.0), m_lastMeasurementTime(0.0), m_hasMeasurement(false), m_lastOk(false),
      m_speedSaturated(false), m_errorIntegral(3, 0.0), m_errorDrift(3, 0.0), m_prevError(3, 0.0), m_prevYaw(0.0),
      m_prevErrorTime(0.0), m_hasPrevError(false)
{
  if (!std::isfinite(rStar) || rStar <= 0.0)
    throw vpException(vpException::badValue, "vpQuadrotorIbvsController: r* must be > 0");
  gains.validate();

  // The servo runs in the level, yaw-only frame H (axes of B at zero roll/pitch) and its virtual camera V
  // (axes R_BC^0, origin p_BC): cVe is the twist transform from H to V.
  vpHomogeneousMatrix hMv;
  const Mat3 R0 = frontCamera();
  vpRotationMatrix R0vp;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      R0vp[i][j] = R0(i, j);
  hMv.buildFrom(bMc.getTranslationVector(), R0vp);
  m_task.setServo(vpServo::EYEINHAND_L_cVe_eJe);
  m_task.setInteractionMatrixType(vpServo::CURRENT);
  m_task.set_cVe(vpVelocityTwistMatrix(hMv.inverse()));
  vpMatrix eJe(6, 4, 0.0); // (vx, vy, vz, wz) of H -> 6-dof twist of H
  eJe[0][0] = eJe[1][1] = eJe[2][2] = eJe[5][3] = 1.0;
  m_task.set_eJe(eJe);
  m_task.setLambda(gains.lambdaZero, gains.lambdaInfinity, gains.lambdaSlope);

  m_s.buildFrom(0.0, 0.0, rStar);
  m_sStar.buildFrom(0.0, 0.0, rStar);
  m_sZ.buildFrom(0.0, 0.0, rStar, 0.0);
  m_sZStar.buildFrom(0.0, 0.0, rStar, 0.0);
  m_task.addFeature(m_s, m_sStar);
  m_task.addFeature(m_sZ, m_sZStar);
}

vpQuadrotorIbvsController::~vpQuadrotorIbvsController()
{
  m_task.kill();
}

void vpQuadrotorIbvsController::reset()
{
  m_vRef_W = 0.0;
  m_yawRateRef = 0.0;
  m_hasMeasurement = false;
  m_lastOk = false;
  m_speedSaturated = false;
  m_errorIntegral = 0.0;
  m_errorDrift = 0.0;
  m_hasPrevError = false;
}

vpColVector vpQuadrotorIbvsController::computeCommand(const vpQuadrotorObservation &obs, double t)
{
  const double qn2 = obs.q_WB.x() * obs.q_WB.x() + obs.q_WB.y() * obs.q_WB.y() + obs.q_WB.z() * obs.q_WB.z() +
                     obs.q_WB.w() * obs.q_WB.w();
  if (!std::isfinite(t) || !finite3(obs.v_W) || !std::isfinite(qn2) || qn2 < 1e-12)
    throw vpException(vpException::badValue, "vpQuadrotorIbvsController: non-finite time, velocity or attitude");

  const Eigen::Quaterniond q(obs.q_WB.w(), obs.q_WB.x(), obs.q_WB.y(), obs.q_WB.z());
  const Mat3 R = q.normalized().toRotationMatrix();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const Mat3 Rz = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 v_W(obs.v_W[0], obs.v_W[1], obs.v_W[2]);

  bool fresh = false;
  if (obs.measurementValid && finite3(obs.bearing) && std::isfinite(obs.range) && obs.range > 0.0) {
    const Vec3 nC(obs.bearing[0], obs.bearing[1], obs.bearing[2]);
    const Vec3 nV = (Rz * frontCamera()).transpose() * R * toEigen(m_bRc) * nC.normalized();
    if (nV.z() > 0.05) { // in front of the virtual camera; otherwise the point feature is meaningless
      const double x = nV.x() / nV.z(), y = nV.y() / nV.z(), Z = obs.range * nV.z();
      m_s.buildFrom(x, y, Z);
      m_sZ.buildFrom(x, y, Z, std::log(Z / m_rStar));
      vpColVector qdot = m_task.computeControlLaw();
      // With the target velocity fed forward below, the drift estimate would count the target motion twice.
      const bool feedForward = m_gains.useTargetVelocity && obs.targetVelocityKnown && finite3(obs.targetVelocity_W);
      if (m_gains.compensateTargetMotion && !feedForward) {
        // Chaumette & Hutchinson's moving-target term: the part of the error rate not explained by our own motion,
        // de/dt_target = (e_k - e_{k-1}) / dt - J qdot_measured, low-pass filtered, is cancelled by -J^+ de/dt.
        const vpColVector e = m_task.getError();
        const vpMatrix J = m_task.getTaskJacobian();
        const Vec3 vH = Rz.transpose() * v_W;
        vpColVector qMeas(4);
        qMeas[0] = vH.x();
        qMeas[1] = vH.y();
        qMeas[2] = vH.z();
        const double h = t - m_prevErrorTime;
        if (m_hasPrevError && h > 1e-6 && h <= m_gains.holdTimeout) {
          double dyaw = yaw - m_prevYaw;
          dyaw = std::atan2(std::sin(dyaw), std::cos(dyaw));
          qMeas[3] = dyaw / h;
          const vpColVector raw = (e - m_prevError) / h - J * qMeas;
          const double a = h / (m_gains.motionFilterTimeConstant + h);
          m_errorDrift = (1.0 - a) * m_errorDrift + a * raw;
        } else {
          m_errorDrift = 0.0;
        }
        m_prevError = e;
        m_prevYaw = yaw;
        m_prevErrorTime = t;
        m_hasPrevError = true;
        qdot -= m_task.getTaskJacobianPseudoInverse() * m_errorDrift;
      }
      if (m_gains.integralGain > 0.0) {
        // PI-IBVS: integrate the task error (clamped, frozen while the speed saturates: anti-windup).
        const vpColVector e = m_task.getError();
        const double h = m_hasMeasurement ? std::min(t - m_lastMeasurementTime, m_gains.holdTimeout) : 0.0;
        if (!m_speedSaturated) {
          m_errorIntegral += h * e;
          const double nI = std::sqrt(m_errorIntegral.sumSquare());
          if (nI > m_gains.integralLimit)
            m_errorIntegral *= m_gains.integralLimit / nI;
        }
        qdot -= m_gains.integralGain * (m_task.getTaskJacobianPseudoInverse() * m_errorIntegral);
      }
      Vec3 vH(qdot[0], qdot[1], qdot[2]);
      if (vH.allFinite() && std::isfinite(qdot[3])) {
        const double sp = vH.norm();
        m_speedSaturated = sp > m_gains.maxSpeed;
        if (m_speedSaturated)
          vH *= m_gains.maxSpeed / sp;
        const Vec3 vRef = Rz * vH;
        for (unsigned int i = 0; i < 3; ++i)
          m_vRef_W[i] = vRef[i];
        m_yawRateRef = std::max(-m_gains.maxYawRate, std::min(m_gains.maxYawRate, qdot[3]));
        m_lastMeasurementTime = t;
        m_hasMeasurement = true;
        fresh = true;
      }
    }
  }
  if (!fresh && (!m_hasMeasurement || t - m_lastMeasurementTime > m_gains.holdTimeout)) {
    m_vRef_W = 0.0; // lost the target: brake to hover
    m_yawRateRef = 0.0;
  }
  m_lastOk = fresh;

  // Velocity loop -> desired thrust vector with limited tilt.
  const Vec3 vRef(m_vRef_W[0], m_vRef_W[1], m_vRef_W[2]);
  Vec3 a = m_gains.velocityGain * (vRef - v_W);
  if (m_gains.useTargetVelocity && obs.targetVelocityKnown && finite3(obs.targetVelocity_W)) {
    // Feed-forward of the target velocity into the velocity reference (only if enabled).
    a += m_gains.velocityGain * Vec3(obs.targetVelocity_W[0], obs.targetVelocity_W[1], obs.targetVelocity_W[2]);
  }
  vpRotationMatrix wRb;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(wRb.data) = R;
  return vpQuadrotorAttitudeLoop(
      wRb, vpColVector({a.x(), a.y(), a.z()}), m_yawRateRef,
      {m_gains.gravity, m_gains.maxTilt, m_gains.maxThrust, m_gains.attitudeGain, m_gains.maxRate, m_gains.maxYawRate});
}
