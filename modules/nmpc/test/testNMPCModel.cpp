// Model and Jacobian tests of the NMPC internals against independent truths: closed forms, finite differences of the
// real geometry, and the 1 kHz rigid-body plant.
#include "../../../apps/nmpc-closed-loop/nmpcTestPlant.h"
#include "nmpcCostEvaluation.h"
#include "vpNMPCModel.h"
#include "vpNMPCOcp.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

using namespace vpNMPCInternal;

namespace {
State randomState(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> d(-1, 1);
  State x;
  x.v = Vec3(3 * d(rng), 2 * d(rng), d(rng));
  x.R = expSO3(Vec3(0.5 * d(rng), 0.5 * d(rng), 2 * d(rng)));
  x.rho = Vec3(6 + 2 * d(rng), 2 * d(rng), d(rng));
  return x;
}
Vec4 randomInput(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> d(-1, 1);
  return Vec4(vpStandardGravity + 5 * d(rng), 3 * d(rng), 3 * d(rng), 1.5 * d(rng));
}
// Error-state difference x1 - x0 (right perturbation for the attitude).
Eigen::Matrix<double, 9, 1> minus(const State &x1, const State &x0)
{
  Eigen::Matrix<double, 9, 1> d;
  d.segment<3>(0) = x1.v - x0.v;
  const Eigen::AngleAxisd aa(x0.R.transpose() * x1.R);
  d.segment<3>(3) = aa.angle() * aa.axis();
  d.segment<3>(6) = x1.rho - x0.rho;
  return d;
}
State plus(const State &x, const Eigen::Matrix<double, 9, 1> &d)
{
  State y = x;
  y.v += d.segment<3>(0);
  y.R = x.R * expSO3(d.segment<3>(3));
  y.rho += d.segment<3>(6);
  return y;
}
} // namespace

TEST(NMPCModel, ExpAndRightJacobianMatchFiniteDifferences)
{
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int t = 0; t < 20; ++t) {
    const Vec3 phi(d(rng), d(rng), d(rng));
    const Mat3 R = expSO3(phi);
    EXPECT_NEAR((R.transpose() * R - Mat3::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR((R - Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix()).norm(), 0, 1e-12);
    const Mat3 Jr = rightJacobianSO3(phi);
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6;
      const Vec3 e = h * Vec3::Unit(i);
      const Eigen::AngleAxisd aa(R.transpose() * expSO3(phi + e));
      EXPECT_NEAR(((aa.angle() * aa.axis()) / h - Jr.col(i)).norm(), 0, 1e-5);
    }
  }
}

TEST(NMPCModel, AttitudeFollowsRdotEqualsRSkewOmega)
{
  // Rdot = R [w]x for constant body rates: compare with a fine Euler integration of the ODE itself.
  ModelParams p;
  State x;
  x.R = expSO3(Vec3(0.3, -0.2, 1.0));
  const Vec4 u(vpStandardGravity, 1.5, -2.0, 0.7);
  State xn;
  step(p, x, u, xn);
  Mat3 R = x.R;
  const int n = 200000;
  for (int i = 0; i < n; ++i)
    R += (p.dt / n) * R * skew(u.tail<3>());
  EXPECT_NEAR((xn.R - R).norm(), 0, 1e-5);
}

TEST(NMPCModel, FreeFallAndHover)
{
  ModelParams p;
  State x;
  x.v = Vec3(1, 2, 3);
  x.rho = Vec3(10, 0, 0);
  State xn;
  step(p, x, Vec4(0, 0, 0, 0), xn); // free fall: v += g dt, rho -= v dt + g dt^2/2
  EXPECT_NEAR((xn.v - (x.v + p.dt * p.g)).norm(), 0, 1e-14);
  EXPECT_NEAR((xn.rho - (x.rho - p.dt * x.v - 0.5 * p.dt * p.dt * p.g)).norm(), 0, 1e-14);
  State h;
  step(p, State(), Vec4(vpStandardGravity, 0, 0, 0), h); // level hover stays put
  EXPECT_NEAR(h.v.norm(), 0, 1e-14);
}

TEST(NMPCModel, DragDecaysVelocityLikeTheLinearOde)
{
  // Level hover thrust, velocity along body x: v_x(t) = v0 exp(-d t); 20 steps of the model vs the closed form.
  ModelParams p;
  p.drag = Vec3(0.1, 0.1, 0.05);
  State x;
  x.v = Vec3(6, 0, 0);
  x.rho = Vec3(20, 0, 0);
  for (int k = 0; k < 20; ++k) {
    State xn;
    step(p, x, Vec4(vpStandardGravity, 0, 0, 0), xn);
    x = xn;
  }
  EXPECT_NEAR(x.v.x(), 6 * std::exp(-0.1 * 1.0), 2e-3);
  EXPECT_NEAR(x.rho.x(), 20 - 60 * (1 - std::exp(-0.1 * 1.0)), 5e-3);
}

TEST(NMPCModel, StepJacobianMatchesFiniteDifferences)
{
  std::mt19937 rng(2);
  ModelParams p;
  p.vT = Vec3(1, -0.5, 0.2);
  for (int t = 0; t < 40; ++t) {
    p.drag = t < 20 ? Vec3::Zero() : Vec3(0.1, 0.2, 0.05);
    const State x = randomState(rng);
    const Vec4 u = randomInput(rng);
    State xn;
    StepJacobian J;
    step(p, x, u, xn, &J);
    const double h = 1e-6;
    for (int i = 0; i < 9; ++i) {
      State xp, xm;
      Eigen::Matrix<double, 9, 1> e = Eigen::Matrix<double, 9, 1>::Zero();
      e[i] = h;
      step(p, plus(x, e), u, xp);
      step(p, plus(x, -e), u, xm);
      const Eigen::Matrix<double, 9, 1> col = (minus(xp, xn) - minus(xm, xn)) / (2 * h);
      EXPECT_NEAR((col - J.A.col(i)).norm(), 0, 1e-6) << "state column " << i;
    }
    for (int i = 0; i < 4; ++i) {
      State xp, xm;
      step(p, x, u + h * Vec4::Unit(i), xp);
      step(p, x, u - h * Vec4::Unit(i), xm);
      const Eigen::Matrix<double, 9, 1> col = (minus(xp, xn) - minus(xm, xn)) / (2 * h);
      EXPECT_NEAR((col - J.B.col(i)).norm(), 0, 1e-6) << "input column " << i;
    }
  }
}

TEST(NMPCModel, FeaturePropagationMatchesTrueGeometry)
{
  // Fly the 1 kHz plant with varying inputs; the model, started from the measured feature, must predict the
  // re-projection of the fixed world point over a 1 s horizon (20 steps).
  nmpcTestPlant plant;
  plant.pT = vpColVector{8.0, 1.0, 2.0};
  plant.v = vpColVector{2.0, 0.5, -0.3};
  ModelParams p;
  const vpColVector n0 = plant.bearing();
  State x = stateFromMeasurement(p, Vec3(n0[0], n0[1], n0[2]), plant.range(), Vec3(2.0, 0.5, -0.3), Mat3::Identity());
  double maxBearingErr = 0, maxRangeErr = 0;
  for (int k = 0; k < 20; ++k) {
    const Vec4 u(vpStandardGravity + 3 * std::sin(0.3 * k), 2 * std::cos(0.2 * k), -1.5 * std::sin(0.25 * k), 0.8);
    plant.step(vpColVector{u[0], u[1], u[2], u[3]}, p.dt);
    State xn;
    step(p, x, u, xn);
    x = xn;
    Vec3 n;
    double r;
    featureOf(p, x, n, r);
    const vpColVector nt = plant.bearing();
    maxBearingErr = std::max(maxBearingErr, (n - Vec3(nt[0], nt[1], nt[2])).norm());
    maxRangeErr = std::max(maxRangeErr, std::abs(r - plant.range()));
  }
  EXPECT_LT(maxBearingErr, 1e-4);
  EXPECT_LT(maxRangeErr, 1e-3);
}

TEST(NMPCModel, FeatureKinematicsOfDesignSection3Agree)
{
  // doc/sphere_so3.md: rdot = -n^T v_C and the bearing rate w = -[n]x v_C / r - (I - n n^T) w_C, compared with a
  // finite difference of the model's (n, r) along a short step.
  ModelParams p;
  p.dt = 1e-5;
  State x;
  x.R = expSO3(Vec3(0.1, 0.2, 0.3));
  x.v = Vec3(2, -1, 0.5);
  x.rho = Vec3(5, 1, -0.5);
  const Vec3 w(0.4, -0.3, 0.8);
  Vec3 n0, n1;
  double r0, r1;
  featureOf(p, x, n0, r0);
  State xn;
  step(p, x, Vec4(vpStandardGravity, w.x(), w.y(), w.z()), xn);
  featureOf(p, xn, n1, r1);
  const Vec3 vC = p.R_BC.transpose() * (x.R.transpose() * x.v + w.cross(p.p_BC));
  const Vec3 wC = p.R_BC.transpose() * w;
  EXPECT_NEAR((r1 - r0) / p.dt, -n0.dot(vC), 1e-3);
  const Vec3 rate = -n0.cross(vC) / r0 - (Mat3::Identity() - n0 * n0.transpose()) * wC; // n_dot = rate x n
  EXPECT_NEAR(((n1 - n0) / p.dt - rate.cross(n0)).norm(), 0, 1e-3);
}

TEST(NMPCModel, HorizonJacobianMatchesFiniteDifferences)
{
  std::mt19937 rng(3);
  // perStage: a per-stage target prediction with tilt and thrust references that follow it.
  for (bool perStage : {false, true})
    for (auto vis : {Visibility::Actual, Visibility::Virtual}) {
      for (auto con : {Constraint::Ttc, Constraint::Distance}) {
        OcpProblem s;
        s.N = 6;
        s.model.vT = Vec3(0.5, 0.2, 0);
        s.model.drag = Vec3(0.1, 0.1, 0.05);
        s.constraint = con;
        s.visibility = vis;
        s.rMin = 7.0; // active distance constraint
        s.tcMin = 0.5;
        s.xMin = -0.02; // narrow bound so the visibility penalty is active
        s.xMax = 0.01;
        s.yMin = -0.05;
        s.yMax = 0.2;
        s.pRef.assign(6, Vec3(2, 0, 0));
        s.sPos = Vec3(1, 2, 3);
        s.sVis = 3;
        if (perStage) {
          for (int k = 0; k <= s.N; ++k) {
            s.targetVel.push_back(Vec3(0.5 + 0.3 * k, 0.2 - 0.1 * k, 0.05 * k));
            if (k < s.N) {
              s.targetStep.push_back(s.model.dt * s.targetVel.back());
              s.tiltRefT.push_back(expSO3(Vec3(0.1 * k, -0.2, 0.05)).transpose());
              s.thrustRef.push_back(vpStandardGravity + 0.5 * k);
            }
          }
        }
        State x0 = randomState(rng);
        x0.R = expSO3(Vec3(0.2, 0.3, 0.1)); // keep the target in front
        x0.v = Vec3(4, 1, 0);
        HorizonCost cost(&s, &x0);
        std::vector<double> U;
        for (int k = 0; k < s.N; ++k) {
          const Vec4 u = randomInput(rng);
          U.insert(U.end(), u.data(), u.data() + 4);
        }
        const int m = kStageRows * s.N, n = 4 * s.N;
        std::vector<double> r(m), J(m * n), rp(m), rm(m);
        const double *par[1] = {U.data()};
        double *jac[1] = {J.data()};
        ASSERT_TRUE(cost.Evaluate(par, r.data(), jac));
        // Rows of the active visibility and constraint terms.
        TermSlot visRows, conRows;
        for (const TermSlot &t : termSlots(s)) {
          const std::string name = t.name ? t.name : "";
          if (name == "visibility" || name == "virtual_visibility")
            visRows = t;
          if (name == "ttc" || name == "distance")
            conRows = t;
        }
        ASSERT_EQ(visRows.rows, 2);
        ASSERT_EQ(conRows.rows, 1);
        int active = 0;
        for (int k = 0; k < s.N; ++k) {
          for (int i = 0; i < visRows.rows; ++i)
            active += r[kStageRows * k + visRows.row + i] != 0;
          active += 2 * (r[kStageRows * k + conRows.row] != 0);
        }
        EXPECT_GE(active, 3) << "the test must exercise the penalties";
        const double h = 1e-6;
        for (int j = 0; j < n; ++j) {
          nmpcEvaluateAround(cost, U, static_cast<size_t>(j), h, rp, rm);
          for (int i = 0; i < m; ++i) {
            // Hinges are non-differentiable at 0: skip rows whose activity changes within the difference.
            if ((rp[i] == 0) != (rm[i] == 0))
              continue;
            EXPECT_NEAR((rp[i] - rm[i]) / (2 * h), J[i * n + j], 2e-5 * (1 + std::abs(J[i * n + j])))
                << "row " << i << " (stage " << i / kStageRows << ", item " << i % kStageRows << ") col " << j;
          }
        }
      }
    }
}
