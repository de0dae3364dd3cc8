// The process models of vpTargetMotionEstimator (vpTargetProcessModel.h): the transition and the process noise of
// the Singer acceleration, Singer jerk, harmonic and rest models against the continuous models integrated with RK4
// (mean and Lyapunov equations), the Singer coefficients against their full series.
#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "vpTargetProcessModel.h"

using namespace vpTargetEstimation;

namespace {
//! The continuous model per axis on [p, v, a, j], written from the model equations: generator and noise density.
void continuousModel(const ModelSpec &m, double alpha, Mat4 &A, Mat4 &Qc)
{
  A.setZero();
  Qc.setZero();
  A(0, 1) = 1.0; // p' = v
  A(1, 2) = 1.0; // v' = a
  switch (m.kind) {
  case ModelSpec::ACCELERATION: // a' = -alpha a + w
    A(2, 2) = -alpha;
    Qc(2, 2) = 2.0 * m.sigma * m.sigma * alpha;
    break;
  case ModelSpec::JERK: // a' = j, j' = -alpha j + w
    A(2, 3) = 1.0;
    A(3, 3) = -alpha;
    Qc(3, 3) = 2.0 * m.sigma * m.sigma * alpha;
    break;
  case ModelSpec::HARMONIC: // a' = j, j' = -omega^2 a + w
    A(2, 3) = 1.0;
    A(3, 2) = -m.omega * m.omega;
    Qc(3, 3) = 2.0 * m.sigma * m.sigma * alpha;
    break;
  case ModelSpec::REST:
    break;
  }
}

//! RK4 over T with n steps of Phi' = A Phi (Phi(0) = I) and P' = A P + P A^T + Qc (P(0) = 0).
void integrate(const Mat4 &A, const Mat4 &Qc, double T, int n, Mat4 &Phi, Mat4 &Q)
{
  Phi.setIdentity();
  Q.setZero();
  const double h = T / n;
  auto fP = [&](const Mat4 &S) -> Mat4 { return A * S + S * A.transpose() + Qc; };
  for (int i = 0; i < n; ++i) {
    const Mat4 k1 = A * Phi, k2 = A * (Phi + h / 2 * k1), k3 = A * (Phi + h / 2 * k2), k4 = A * (Phi + h * k3);
    Phi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const Mat4 l1 = fP(Q), l2 = fP(Q + h / 2 * l1), l3 = fP(Q + h / 2 * l2), l4 = fP(Q + h * l3);
    Q += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
  }
}

ModelSpec spec(ModelSpec::Kind kind, double sigma, double omega = 0.0)
{
  ModelSpec m;
  m.kind = kind;
  m.sigma = sigma;
  m.omega = omega;
  return m;
}

const struct
{
  const char *name;
  ModelSpec model;
  double tau, T;
} kCases[] = {
    {"Singer acceleration", spec(ModelSpec::ACCELERATION, 3.0), 1.0, 0.05},
    {"Singer acceleration, alpha T = 5", spec(ModelSpec::ACCELERATION, 3.0), 0.01, 0.05},
    {"Singer acceleration, alpha T = 5e-5", spec(ModelSpec::ACCELERATION, 0.5), 1000.0, 0.05},
    {"Singer acceleration, long step", spec(ModelSpec::ACCELERATION, 1.0), 2.0, 0.5},
    {"Singer jerk", spec(ModelSpec::JERK, 10.0), 1.0, 0.05},
    {"Singer jerk, alpha T = 2.5", spec(ModelSpec::JERK, 5.0), 0.02, 0.05},
    {"harmonic 1 rad/s", spec(ModelSpec::HARMONIC, 1.0, 1.0), 1.0, 0.05},
    {"harmonic 20 rad/s, long step", spec(ModelSpec::HARMONIC, 2.0, 20.0), 1.0, 0.5},
    {"harmonic 0 rad/s", spec(ModelSpec::HARMONIC, 1.0, 0.0), 1.0, 0.05},
};
} // namespace

TEST(TargetProcessModel, TransitionAndNoiseAreTheContinuousModelIntegrated)
{
  for (const auto &c : kCases) {
    const double alpha = 1.0 / c.tau;
    Mat4 A, Qc, Phi, Q;
    continuousModel(c.model, alpha, A, Qc);
    // RK4 error ~ (rate h)^4 per step: 20000 steps over T keep it below 1e-12 of the largest entries.
    integrate(A, Qc, c.T, 20000, Phi, Q);
    const Mat4 F = perAxisTransition(c.model, alpha, c.T), Qm = perAxisProcessNoise(c.model, alpha, c.T);
    if (!c.model.hasJerk()) { // the acceleration model holds j = 0: its jerk row and column are not part of it
      Phi.row(3).setZero();
      Phi.col(3).setZero();
      Phi(3, 3) = F(3, 3);
    }
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        EXPECT_NEAR(F(i, j), Phi(i, j), 1e-10 * (1.0 + std::fabs(Phi(i, j)))) << c.name << " Phi" << i << j;
        EXPECT_NEAR(Qm(i, j), Q(i, j), 1e-9 * std::sqrt(Q(i, i) * Q(j, j)) + 1e-300) << c.name << " Q" << i << j;
      }
    // Q is a covariance: symmetric (to rounding), positive semi-definite.
    EXPECT_LE((Qm - Qm.transpose()).cwiseAbs().maxCoeff(), 1e-15 * Qm.cwiseAbs().maxCoeff()) << c.name;
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Mat4>(Qm).eigenvalues().minCoeff(), -1e-12 * Qm.norm()) << c.name;
  }
}

TEST(TargetProcessModel, HarmonicTransitionIsTheClosedFormOscillation)
{
  // a(t) = a0 cos(w t) + (j0 / w) sin(w t), j(t) = -a0 w sin(w t) + j0 cos(w t): the (a, j) block of exp(A T).
  for (double w : {0.3, 1.33, 7.0}) {
    const double T = 0.4;
    const Mat4 F = perAxisTransition(spec(ModelSpec::HARMONIC, 1.0, w), 1.0, T);
    EXPECT_NEAR(F(2, 2), std::cos(w * T), 1e-13);
    EXPECT_NEAR(F(2, 3), std::sin(w * T) / w, 1e-13);
    EXPECT_NEAR(F(3, 2), -w * std::sin(w * T), 1e-12);
    EXPECT_NEAR(F(3, 3), std::cos(w * T), 1e-13);
    // v(T) - v0 = integral of a: a0 sin(w T) / w + j0 (1 - cos(w T)) / w^2.
    EXPECT_NEAR(F(1, 2), std::sin(w * T) / w, 1e-13);
    EXPECT_NEAR(F(1, 3), (1.0 - std::cos(w * T)) / (w * w), 1e-13);
  }
}

TEST(TargetProcessModel, RestModelIsARandomWalkOfThePosition)
{
  const ModelSpec rest = spec(ModelSpec::REST, 0.01);
  const Mat4 F = perAxisTransition(rest, 1.0, 0.05), Q = perAxisProcessNoise(rest, 1.0, 0.05);
  Mat4 F0 = Mat4::Zero(), Q0 = Mat4::Zero();
  F0(0, 0) = 1.0;                // p kept, v = a = j = 0
  Q0(0, 0) = 0.01 * 0.01 * 0.05; // variance of a Wiener process of density sigma^2 after T
  EXPECT_EQ(F, F0);
  EXPECT_DOUBLE_EQ(Q(0, 0), Q0(0, 0));
  EXPECT_EQ((Q - Q0).cwiseAbs().maxCoeff(), 0.0);
}

TEST(TargetProcessModel, SingerCoefficientsMatchTheirSeries)
{
  // c1 = t sum_k (-x)^k / (k+1)!, c2 = t^2 sum_k (-x)^k / (k+2)!, x = alpha t: summed in long double to 40 terms, on
  // both sides of the switch between the series and the closed form of singerC2 (x = 1e-2), where both are at their
  // worst: the series stops at x^4 (its remainder x^5 / 5040, 2e-14 of c2 / t^2 = 1/2), the closed form cancels
  // (an ulp of x over x^2 / 2, 4e-14).
  for (double x : {1e-8, 1e-4, 0.0099, 0.0101, 0.3, 2.0}) {
    const double alpha = 2.0, t = x / alpha;
    long double s1 = 0, s2 = 0, term = 1; // term = (-x)^k / k!
    for (int k = 0; k < 40; ++k) {
      s1 += term / (k + 1);
      s2 += term / ((k + 1) * (k + 2));
      term *= -static_cast<long double>(x) / (k + 1);
    }
    EXPECT_NEAR(singerC1(alpha, t), static_cast<double>(t * s1), 1e-15 * t) << x;
    EXPECT_NEAR(singerC2(alpha, t), static_cast<double>(t * t * s2), 1e-13 * t * t) << x;
  }
}

TEST(TargetProcessModel, PerAxisMatrixActsOnEachAxisAlike)
{
  // (B (x) I_3) x applies B to [p_i, v_i, a_i, j_i] of each axis i.
  Mat4 B;
  B << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16;
  Vec12 x;
  for (int i = 0; i < 12; ++i)
    x[i] = 0.1 * i * i - 1.0;
  const Vec12 y = perAxis(B) * x;
  for (int ax = 0; ax < 3; ++ax) {
    const Eigen::Vector4d s(x[ax], x[3 + ax], x[6 + ax], x[9 + ax]), t = B * s;
    for (int k = 0; k < 4; ++k)
      EXPECT_DOUBLE_EQ(y[3 * k + ax], t[k]);
  }
}
