#include "vpNMPCModel.h"

#include <cmath>

namespace vpNMPCInternal {
Mat3 skew(const Vec3 &v)
{
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Mat3 expSO3(const Vec3 &phi)
{
  const double t2 = phi.squaredNorm();
  const Mat3 K = skew(phi);
  double a, b; // R = I + a K + b K^2
  if (t2 < 1e-10) {
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
  } else {
    const double t = std::sqrt(t2);
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  return Mat3::Identity() + a * K + b * K * K;
}

Mat3 rightJacobianSO3(const Vec3 &phi)
{
  const double t2 = phi.squaredNorm();
  const Mat3 K = skew(phi);
  double a, b; // Jr = I - a K + b K^2
  if (t2 < 1e-10) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Mat3::Identity() - a * K + b * K * K;
}

Vec3 logSO3(const Mat3 &R)
{
  // Eigen's AngleAxis goes through a quaternion, which is accurate at every angle (incl. near pi).
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Mat3 rightJacobianInvSO3(const Vec3 &phi)
{
  const double t2 = phi.squaredNorm();
  const Mat3 K = skew(phi);
  double b; // Jr^-1 = I + K/2 + b K^2
  if (t2 < 1e-8) {
    b = 1.0 / 12.0 + t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    b = 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  }
  return Mat3::Identity() + 0.5 * K + b * K * K;
}

State boxplus(const State &x, const Eigen::Matrix<double, 9, 1> &d)
{
  State y;
  y.v = x.v + d.head<3>();
  y.R = x.R * expSO3(d.segment<3>(3));
  y.rho = x.rho + d.tail<3>();
  return y;
}

Eigen::Matrix<double, 9, 1> boxminus(const State &x, const State &y)
{
  Eigen::Matrix<double, 9, 1> d;
  d << x.v - y.v, logSO3(y.R.transpose() * x.R), x.rho - y.rho;
  return d;
}

namespace {
// The step with the target displacement dpT, or (dpT == nullptr) with the constant target velocity p.vT.
void stepImpl(const ModelParams &p, const State &x, const Vec4 &u, const Vec3 *dpT, State &xn, StepJacobian *J)
{
  const double dt = p.dt;
  const double c = u[0];
  const Vec3 w = u.tail<3>();
  const Vec3 ez = Vec3::UnitZ();
  const Vec3 phiH = 0.5 * dt * w, phi = dt * w;
  const Mat3 ExpH = expSO3(phiH), Exp1 = expSO3(phi);
  const Vec3 Eh = ExpH.col(2), E1 = Exp1.col(2);
  const Vec3 Iv = dt / 6.0 * (ez + 4.0 * Eh + E1);
  const Vec3 Ip = dt * dt / 6.0 * (ez + 2.0 * Eh);
  const Vec3 RIv = x.R * Iv, RIp = x.R * Ip;

  const Vec3 wB = x.R.transpose() * x.v; // velocity in body axes, for the drag
  const Vec3 DwB = p.drag.cwiseProduct(wB);
  const Vec3 aDrag = -(x.R * DwB);
  xn.v = x.v + dt * p.g + c * RIv + dt * aDrag;
  xn.rho = (dpT ? Vec3(x.rho + *dpT - dt * x.v) : Vec3(x.rho + dt * (p.vT - x.v))) - 0.5 * dt * dt * p.g - c * RIp -
           0.5 * dt * dt * aDrag;
  xn.R = x.R * Exp1;

  if (J) {
    const Mat3 ezx = skew(ez);
    const Mat3 dEh = -0.5 * dt * ExpH * ezx * rightJacobianSO3(phiH);
    const Mat3 dE1 = -dt * Exp1 * ezx * rightJacobianSO3(phi);
    const Mat3 dIv = dt / 6.0 * (4.0 * dEh + dE1);
    const Mat3 dIp = dt * dt / 3.0 * dEh;
    J->A.setZero();
    J->A.block<3, 3>(0, 0).setIdentity();
    J->A.block<3, 3>(0, 3) = -c * x.R * skew(Iv);
    J->A.block<3, 3>(3, 3) = Exp1.transpose();
    J->A.block<3, 3>(6, 0) = -dt * Mat3::Identity();
    J->A.block<3, 3>(6, 3) = c * x.R * skew(Ip);
    J->A.block<3, 3>(6, 6).setIdentity();
    if (!p.drag.isZero()) {
      // a_d = -R D R^T v: d/dv = -R D R^T; d/dtheta (R = R Exp(dtheta)) = -R (D [w_B]x - [D w_B]x).
      const Mat3 D = p.drag.asDiagonal();
      const Mat3 dAdv = -x.R * D * x.R.transpose();
      const Mat3 dAdth = -x.R * (D * skew(wB) - skew(DwB));
      J->A.block<3, 3>(0, 0) += dt * dAdv;
      J->A.block<3, 3>(0, 3) += dt * dAdth;
      J->A.block<3, 3>(6, 0) -= 0.5 * dt * dt * dAdv;
      J->A.block<3, 3>(6, 3) -= 0.5 * dt * dt * dAdth;
    }
    J->B.setZero();
    J->B.block<3, 1>(0, 0) = RIv;
    J->B.block<3, 3>(0, 1) = c * x.R * dIv;
    J->B.block<3, 3>(3, 1) = dt * rightJacobianSO3(phi);
    J->B.block<3, 1>(6, 0) = -RIp;
    J->B.block<3, 3>(6, 1) = -c * x.R * dIp;
  }
}

} // namespace

void step(const ModelParams &p, const State &x, const Vec4 &u, const Vec3 &dpT, State &xn, StepJacobian *J)
{
  stepImpl(p, x, u, &dpT, xn, J);
}

void step(const ModelParams &p, const State &x, const Vec4 &u, State &xn, StepJacobian *J)
{
  stepImpl(p, x, u, nullptr, xn, J);
}

void featureOf(const ModelParams &p, const State &x, Vec3 &n, double &r)
{
  const Vec3 pC = p.R_BC.transpose() * (x.R.transpose() * x.rho - p.p_BC);
  r = pC.norm();
  // A predicted trajectory may pass through the target: keep the bearing defined (and the residuals finite).
  if (!(r > 1e-12)) {
    r = 1e-12;
    n = Vec3::UnitZ();
    return;
  }
  n = pC / r;
}

State stateFromMeasurement(const ModelParams &p, const Vec3 &n, double r, const Vec3 &v_W, const Mat3 &R_WB)
{
  State x;
  x.v = v_W;
  x.R = R_WB;
  x.rho = R_WB * (p.R_BC * n * r + p.p_BC);
  return x;
}

} // namespace vpNMPCInternal
