#include <visp3/quadrotor/vpQuadrotorSimulator.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include <visp3/core/vpException.h>

namespace {
using Vec3 = Eigen::Vector3d;
using MapV3 = Eigen::Map<Eigen::Vector3d>;

double clampAbs(double v, double lim)
{
  return std::max(-lim, std::min(lim, v));
}

bool finiteVec(const vpColVector &v, unsigned int n)
{
  if (v.size() != n)
    return false;
  for (unsigned int i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      return false;
  return true;
}
} // namespace

vpQuadrotorSimulator::vpQuadrotorSimulator(const vpQuadrotorParameters &params)
    : m_params(params), m_p{0, 0, 0}, m_v{0, 0, 0}, m_q{0, 0, 0, 1}, m_w{0, 0, 0}, m_tau{0, 0, 0},
      m_c(params.gravity), m_rateIntegral{0, 0, 0}, m_prevRateError{0, 0, 0}, m_time(0.0)
{
  m_params.validate();
}

void vpQuadrotorSimulator::setState(const vpQuadrotorState &s)
{
  if (!finiteVec(s.p_W, 3) || !finiteVec(s.v_W, 3) || !finiteVec(s.w_B, 3) || !finiteVec(s.torque_B, 3) ||
      !std::isfinite(s.thrust)) {
    throw vpException(vpException::badValue, "vpQuadrotorSimulator::setState: non-finite or mis-sized state");
  }
  const double qn =
      std::sqrt(s.q_WB.x() * s.q_WB.x() + s.q_WB.y() * s.q_WB.y() + s.q_WB.z() * s.q_WB.z() + s.q_WB.w() * s.q_WB.w());
  if (!std::isfinite(qn) || qn < 1e-9) {
    throw vpException(vpException::badValue, "vpQuadrotorSimulator::setState: invalid attitude quaternion");
  }
  for (int i = 0; i < 3; ++i) {
    m_p[i] = s.p_W[i];
    m_v[i] = s.v_W[i];
    m_w[i] = s.w_B[i];
    m_tau[i] = s.torque_B[i];
    m_rateIntegral[i] = 0.0;
    m_prevRateError[i] = 0.0;
  }
  m_q = {s.q_WB.x() / qn, s.q_WB.y() / qn, s.q_WB.z() / qn, s.q_WB.w() / qn};
  m_c = s.thrust;
  m_time = 0.0;
}

vpQuadrotorState vpQuadrotorSimulator::getState() const
{
  vpQuadrotorState s;
  for (unsigned int i = 0; i < 3; ++i) {
    s.p_W[i] = m_p[i];
    s.v_W[i] = m_v[i];
    s.w_B[i] = m_w[i];
    s.torque_B[i] = m_tau[i];
  }
  s.q_WB = vpQuaternionVector(m_q[0], m_q[1], m_q[2], m_q[3]);
  s.thrust = m_c;
  return s;
}

void vpQuadrotorSimulator::step(const vpColVector &u, double dt)
{
  if (u.size() != 4) {
    throw vpException(vpException::dimensionError, "vpQuadrotorSimulator::step: command must be [c, wx, wy, wz]");
  }
  if (!finiteVec(u, 4)) {
    throw vpException(vpException::badValue, "vpQuadrotorSimulator::step: non-finite command");
  }
  if (!std::isfinite(dt) || dt <= 0.0) {
    throw vpException(vpException::badValue, "vpQuadrotorSimulator::step: dt must be finite and > 0 (got %.15g)", dt);
  }
  // Saturate the command once: the on-board controller never sees values outside its limits.
  double cmd[4];
  cmd[0] = std::max(m_params.thrustMin, std::min(m_params.thrustMax, m_params.thrustGain * u[0]));
  for (unsigned int i = 0; i < 3; ++i)
    cmd[i + 1] = clampAbs(u[i + 1], m_params.rateMax[i]);

  const int n = std::max(1, static_cast<int>(std::ceil(dt * m_params.innerRate - 1e-9)));
  const double h = dt / n;
  for (int k = 0; k < n; ++k)
    innerStep(cmd, h);
  m_time += dt;
}

void vpQuadrotorSimulator::innerStep(const double cmd[4], double h)
{
  const vpQuadrotorParameters &P = m_params;
  const Vec3 J(P.inertia[0], P.inertia[1], P.inertia[2]);
  MapV3 w(m_w.data()), tau(m_tau.data()), v(m_v.data()), p(m_p.data());
  Eigen::Map<Eigen::Quaterniond> q(m_q.data()); // Eigen's storage is (x, y, z, w), like ours

  // Body-rate PID with gyroscopic feed-forward, then torque saturation and first-order motor lag.
  const Vec3 Jw = J.cwiseProduct(w);
  const Vec3 gyro = w.cross(Jw);
  Vec3 tauDes;
  for (int i = 0; i < 3; ++i) {
    const double e = cmd[i + 1] - w[i];
    const double de = (e - m_prevRateError[i]) / h;
    m_prevRateError[i] = e;
    // Conditional integration (anti-windup): the integrator only runs while the torque is not saturated.
    const double iTrial = m_rateIntegral[i] + e * h;
    const double tauTrial = J[i] * (P.rateKp[i] * e + P.rateKi[i] * iTrial + P.rateKd[i] * de) + gyro[i];
    if (std::fabs(tauTrial) <= P.torqueMax[i])
      m_rateIntegral[i] = iTrial;
    tauDes[i] = J[i] * (P.rateKp[i] * e + P.rateKi[i] * m_rateIntegral[i] + P.rateKd[i] * de) + gyro[i];
    tauDes[i] = clampAbs(tauDes[i], P.torqueMax[i]);
  }
  const double aTau = 1.0 - std::exp(-h / P.torqueTimeConstant);
  tau += aTau * (tauDes - tau);
  const double aC = 1.0 - std::exp(-h / P.thrustTimeConstant);
  m_c += aC * (cmd[0] - m_c);

  // Rotational dynamics (semi-implicit Euler), then the attitude on SO(3) with the new rate.
  w += (tau - gyro).cwiseQuotient(J) * h;
  const Vec3 phi = w * h;
  const double angle = phi.norm();
  Eigen::Quaterniond dq;
  if (angle > 1e-12) {
    dq = Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
  } else {
    dq = Eigen::Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
  }
  const Eigen::Matrix3d R = q.toRotationMatrix();
  q = (q * dq).normalized();

  // Translational dynamics: thrust along z_B, gravity, linear drag in body axes.
  const Vec3 D(P.dragCoefficients[0], P.dragCoefficients[1], P.dragCoefficients[2]);
  const Vec3 a = R.col(2) * m_c + Vec3(0.0, 0.0, -P.gravity) - R * D.cwiseProduct(R.transpose() * v);
  const Vec3 vNew = v + a * h;
  p += 0.5 * (v + vNew) * h;
  v = vNew;
}
