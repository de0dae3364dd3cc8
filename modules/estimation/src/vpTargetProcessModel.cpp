#include "vpTargetProcessModel.h"

#include <algorithm>
#include <cmath>

#include <unsupported/Eigen/MatrixFunctions>

namespace vpTargetEstimation {
double singerC1(double alpha, double t)
{
  return -std::expm1(-alpha * t) / alpha;
}

double singerC2(double alpha, double t)
{
  const double x = alpha * t;
  if (x < 1e-2)
    return t * t * (0.5 - x / 6.0 + x * x / 24.0 - x * x * x / 120.0 + x * x * x * x / 720.0);
  return (std::expm1(-x) + x) / (alpha * alpha);
}

Mat4 perAxisGenerator(const ModelSpec &m, double alpha)
{
  Mat4 A = Mat4::Zero();
  A(0, 1) = 1.0;
  A(1, 2) = 1.0;
  if (m.kind == ModelSpec::ACCELERATION) {
    A(2, 2) = -alpha;
  } else {
    A(2, 3) = 1.0;
    if (m.kind == ModelSpec::JERK)
      A(3, 3) = -alpha;
    else
      A(3, 2) = -m.omega * m.omega;
  }
  return A;
}

Mat4 perAxisTransition(const ModelSpec &m, double alpha, double T)
{
  if (m.kind == ModelSpec::REST) {
    Mat4 F = Mat4::Zero();
    F(0, 0) = 1.0;
    return F;
  }
  if (!m.hasJerk()) {
    Mat4 F = Mat4::Zero();
    F(0, 0) = 1.0;
    F(0, 1) = T;
    F(0, 2) = singerC2(alpha, T);
    F(1, 1) = 1.0;
    F(1, 2) = singerC1(alpha, T);
    F(2, 2) = std::exp(-alpha * T);
    return F;
  }
  return (perAxisGenerator(m, alpha) * T).exp();
}

Mat4 perAxisProcessNoise(const ModelSpec &m, double alpha, double T)
{
  if (m.kind == ModelSpec::REST) {
    Mat4 Q = Mat4::Zero();
    Q(0, 0) = m.sigma * m.sigma * T;
    return Q;
  }
  const bool jerk = m.hasJerk();
  const double sigma = m.sigma;
  const double rate = std::max(alpha, m.kind == ModelSpec::HARMONIC ? m.omega : 0.0);
  unsigned int k = 0;
  double h = T;
  while (rate * h > 0.5 && k < 200) {
    h *= 0.5;
    ++k;
  }
  const Mat4 A = perAxisGenerator(m, alpha);
  Mat4 Qc = Mat4::Zero();
  const int driven = jerk ? 3 : 2;
  Qc(driven, driven) = 2.0 * sigma * sigma * alpha;
  Eigen::Matrix<double, 8, 8> C = Eigen::Matrix<double, 8, 8>::Zero();
  C.block<4, 4>(0, 0) = -A * h;
  C.block<4, 4>(0, 4) = Qc * h;
  C.block<4, 4>(4, 4) = A.transpose() * h;
  const Eigen::Matrix<double, 8, 8> E = C.exp();
  Mat4 F = E.block<4, 4>(4, 4).transpose();
  Mat4 Q = F * E.block<4, 4>(0, 4);
  Q = 0.5 * (Q + Q.transpose());
  for (unsigned int i = 0; i < k; ++i) {
    Q = F * Q * F.transpose() + Q;
    F = F * F;
  }
  Q = 0.5 * (Q + Q.transpose());
  if (!jerk) { // exact zeros in the unused jerk block
    Q.row(3).setZero();
    Q.col(3).setZero();
  }
  return Q;
}

Mat12 perAxis(const Mat4 &B)
{
  Mat12 M = Mat12::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      M.block<3, 3>(3 * i, 3 * j) = B(i, j) * Mat3::Identity();
  return M;
}

void modelMatrices(const ModelSpec &m, double alpha, double dt, double velocityNoise, Mat12 &F, Mat12 &Q)
{
  F = perAxis(perAxisTransition(m, alpha, dt));
  Q = perAxis(perAxisProcessNoise(m, alpha, dt));
  Q.block<3, 3>(0, 0) += velocityNoise * velocityNoise * dt * dt * Mat3::Identity();
}
} // namespace vpTargetEstimation
