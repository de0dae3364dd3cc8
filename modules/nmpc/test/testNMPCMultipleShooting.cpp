// Multiple-shooting transcription of vpServoNMPC against independent truths: finite differences of the stage
// residuals, the SO(3) log identities, the single-shooting solution of the same problem, and the closed loop.
#include "nmpcClosedLoop.h"
#include "nmpcCostEvaluation.h"
#include "vpNMPCModel.h"
#include "vpNMPCMultipleShooting.h"
#include "vpNMPCOcp.h"

#include <gtest/gtest.h>
#include <visp3/vs/vpServoException.h>

#include <iostream>
#include <limits>

#include <random>

using namespace vpNMPCInternal;
using Vec9 = Eigen::Matrix<double, 9, 1>;

namespace {
State someState(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> d(-1, 1);
  State x;
  x.v = Vec3(4 + d(rng), d(rng), 0.5 * d(rng));
  x.R = expSO3(Vec3(0.2 * d(rng), 0.3 * d(rng), 0.3 * d(rng)));
  x.rho = Vec3(6 + d(rng), d(rng), 0.5 * d(rng));
  return x;
}

OcpSettings activeSettings(int N)
{
  OcpSettings s;
  s.N = N;
  s.model.vT = Vec3(0.5, 0.2, 0);
  s.model.drag = Vec3(0.1, 0.1, 0.05);
  s.tcMin = 0.5;  // active TTC row
  s.xMin = -0.02; // narrow bound: active visibility rows
  s.xMax = 0.01;
  s.pRef.assign(static_cast<size_t>(N), Vec3(2, 0, 0));
  s.sVis = 3;
  s.multipleShooting = true;
  s.sDefect = 100;
  return s;
}

// A 20-step approach with the runner's image bound and TTC, and a state 8 m from the target, moving.
OcpSettings approachSettings(int N)
{
  OcpSettings s = activeSettings(N);
  s.xMin = -0.74;
  s.xMax = 0.74;
  s.tcMin = 2.0;
  s.sDefect = 316.2;
  s.pRef.assign(static_cast<size_t>(N), Vec3(2.1, 0, 0));
  return s;
}
State approachState()
{
  State x0;
  x0.v = Vec3(2.0, 0.3, 0.0);
  x0.R = expSO3(Vec3(0.05, 0.1, 0.05));
  x0.rho = Vec3(8.0, 0.5, -0.3);
  return x0;
}
const Vec4 kLo(2, -6, -6, -2), kHi(20, 6, 6, 2);
// Solve from a hover warm start with up to maxIterations iterations.
SolveReport solveFromHover(OcpSolver &solver, const OcpSettings &s, const State &x0, int maxIterations)
{
  solver.setup(s, kLo, kHi, maxIterations, 10.0);
  for (int k = 0; k < s.N; ++k)
    Eigen::Map<Vec4>(solver.controls().data() + 4 * k) = Vec4(9.81, 0, 0, 0);
  return solver.solve(x0);
}
} // namespace

TEST(NMPCMultipleShooting, LogInvertsExpAndInverseRightJacobianMatchesFiniteDifferences)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int t = 0; t < 50; ++t) {
    const Vec3 phi = (t < 25 ? 1.0 : 3.0) * Vec3(d(rng), d(rng), d(rng)) / std::sqrt(3.0); // up to ~0.95 pi
    EXPECT_NEAR((logSO3(expSO3(phi)) - phi).norm(), 0, 1e-10);
    // Log(Exp(phi) Exp(h e_i)) - phi ~ Jr^-1(phi) h e_i
    const Mat3 JrInv = rightJacobianInvSO3(phi);
    EXPECT_NEAR((JrInv * rightJacobianSO3(phi) - Mat3::Identity()).norm(), 0, 1e-9);
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6;
      const Vec3 num =
          (logSO3(expSO3(phi) * expSO3(h * Vec3::Unit(i))) - logSO3(expSO3(phi) * expSO3(-h * Vec3::Unit(i)))) /
          (2 * h);
      EXPECT_NEAR((num - JrInv.col(i)).norm(), 0, 1e-6) << "phi " << phi.transpose();
    }
  }
  EXPECT_NEAR(logSO3(Mat3::Identity()).norm(), 0, 1e-15);
}

TEST(NMPCMultipleShooting, StageJacobianMatchesFiniteDifferences)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-1, 1);
  const int N = 3;
  const OcpSettings s = activeSettings(N);
  const State x0 = someState(rng);
  std::vector<State> xbar(N + 1);
  for (int k = 1; k <= N; ++k)
    xbar[static_cast<size_t>(k)] = someState(rng); // far from a rollout: large defects
  for (int k = 1; k <= N; ++k) {
    ShootingStageCost cost(&s, k, &x0, &xbar);
    // Parameter values: non-zero state offsets and a generic input.
    std::vector<std::vector<double>> par;
    if (k > 1)
      par.push_back({0.2 * d(rng), 0.1 * d(rng), 0.1 * d(rng), 0.3 * d(rng), 0.2 * d(rng), 0.4 * d(rng), 0.1 * d(rng),
                     0.1 * d(rng), 0.1 * d(rng)});
    par.push_back({9.81 + 4 * d(rng), 2 * d(rng), 2 * d(rng), d(rng)});
    par.push_back({0.2 * d(rng), 0.1 * d(rng), 0.1 * d(rng), 0.3 * d(rng), 0.2 * d(rng), 0.4 * d(rng), 0.1 * d(rng),
                   0.1 * d(rng), 0.1 * d(rng)});
    const size_t nb = par.size();
    ASSERT_EQ(cost.parameter_block_sizes().size(), nb);
    std::vector<std::vector<double>> J;
    std::vector<double> r, rp, rm;
    ASSERT_TRUE(nmpcEvaluate(cost, par, r, &J));
    double defect = 0;
    for (int i = kStageRows; i < kShootingRows; ++i)
      defect = std::max(defect, std::abs(r[static_cast<size_t>(i)]));
    EXPECT_GT(defect, 1.0) << "the continuity rows must be exercised away from zero";
    const double h = 1e-6;
    for (size_t b = 0; b < nb; ++b) {
      const size_t n = par[b].size();
      for (size_t j = 0; j < n; ++j) {
        std::vector<std::vector<double>> pp = par, pm = par;
        pp[b][j] += h;
        pm[b][j] -= h;
        ASSERT_TRUE(nmpcEvaluate(cost, pp, rp));
        ASSERT_TRUE(nmpcEvaluate(cost, pm, rm));
        for (int i = 0; i < kShootingRows; ++i) {
          if ((rp[static_cast<size_t>(i)] == 0) != (rm[static_cast<size_t>(i)] == 0))
            continue; // hinge switching inside the difference
          const double num = (rp[static_cast<size_t>(i)] - rm[static_cast<size_t>(i)]) / (2 * h);
          const double ana = J[b][static_cast<size_t>(i) * n + j];
          EXPECT_NEAR(num, ana, 2e-5 * (1 + std::abs(ana)))
              << "stage " << k << " block " << b << " row " << i << " col " << j;
        }
      }
    }
  }
}

TEST(NMPCMultipleShooting, ZeroDefectOnARolloutAndSameCostAsSingleShooting)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-1, 1);
  const int N = 8;
  OcpSettings s = activeSettings(N);
  const State x0 = someState(rng);
  std::vector<double> U;
  for (int k = 0; k < N; ++k) {
    const Vec4 u(9.81 + 3 * d(rng), d(rng), d(rng), 0.5 * d(rng));
    U.insert(U.end(), u.data(), u.data() + 4);
  }
  std::vector<State> xs(N + 1);
  xs[0] = x0;
  for (int k = 0; k < N; ++k)
    step(s.model, xs[static_cast<size_t>(k)], Eigen::Map<const Vec4>(U.data() + 4 * k), xs[static_cast<size_t>(k + 1)]);
  double msCost = 0;
  const std::vector<double> zero(9, 0.0);
  std::vector<double> r(kShootingRows);
  for (int k = 1; k <= N; ++k) {
    ShootingStageCost cost(&s, k, &x0, &xs);
    const double *u = U.data() + 4 * (k - 1);
    std::vector<const double *> p =
        k == 1 ? std::vector<const double *>{u, zero.data()} : std::vector<const double *>{zero.data(), u, zero.data()};
    ASSERT_TRUE(cost.Evaluate(p.data(), r.data(), nullptr));
    for (int i = kStageRows; i < kShootingRows; ++i)
      EXPECT_NEAR(r[static_cast<size_t>(i)], 0, 1e-9) << "stage " << k;
    for (double v : r)
      msCost += 0.5 * v * v;
  }
  // The single-shooting cost of the same controls (the OcpSolver evaluates it by its own rollout).
  OcpSolver solver;
  s.multipleShooting = false;
  solver.setup(s, Vec4(0, -10, -10, -10), Vec4(30, 10, 10, 10), 5, 1.0);
  EXPECT_NEAR(msCost, solver.cost(x0, U), 1e-9 * (1 + msCost));
  // ... and the cost Ceres sees for single shooting (the horizon block's residuals) is the same number.
  State x0copy = x0;
  HorizonCost horizon(&s, &x0copy);
  std::vector<double> rh(static_cast<size_t>(kStageRows * N));
  const double *ph[1] = {U.data()};
  ASSERT_TRUE(horizon.Evaluate(ph, rh.data(), nullptr));
  double ssCost = 0;
  for (double v : rh)
    ssCost += 0.5 * v * v;
  EXPECT_NEAR(ssCost, solver.cost(x0, U), 1e-9 * (1 + ssCost));
}

TEST(NMPCMultipleShooting, ConvergedPlanMatchesSingleShootingAndTightensWithTheWeight)
{
  // Same problem, both transcriptions iterated to convergence from the same hover warm start: the multiple-shooting
  // optimum approaches the single-shooting one as the continuity weight grows.
  const int N = 20;
  const OcpSettings s = approachSettings(N);
  const State x0 = approachState();
  auto solve = [&](bool multiple, double sDefect) {
    OcpSettings c = s;
    c.multipleShooting = multiple;
    c.sDefect = sDefect;
    OcpSolver solver;
    const SolveReport rep = solveFromHover(solver, c, x0, 200);
    EXPECT_TRUE(rep.usable);
    return std::make_pair(solver.controls(), rep.maxDefect);
  };
  const auto ss = solve(false, 0).first;
  double prevErr = 1e9, prevDefect = 1e9;
  for (double w : {30.0, 100.0, 300.0}) {
    const auto [ms, defect] = solve(true, w);
    double err = 0;
    for (int k = 0; k < 4; ++k) // the first control is the one applied
      err = std::max(err, std::abs(ms[static_cast<size_t>(k)] - ss[static_cast<size_t>(k)]));
    EXPECT_LT(err, prevErr * 1.05) << "sqrt weight " << w;
    EXPECT_LT(defect, prevDefect) << "sqrt weight " << w;
    prevErr = err;
    prevDefect = defect;
    std::cout << "sqrt(w_c) " << w << ": max |u0_ms - u0_ss| " << err << ", max defect " << defect << std::endl;
  }
  EXPECT_LT(prevErr, 0.05);    // default-like weight: first control within 0.05 (m/s^2, rad/s)
  EXPECT_LT(prevDefect, 0.01); // and dynamics within 1 cm, 10 mrad, 1 cm/s
}

TEST(NMPCMultipleShooting, ClosedLoopStationaryApproach)
{
  vpServoNMPCConfig cfg = nmpcTestConfig();
  cfg.shooting = vpServoNMPCConfig::SHOOTING_MULTIPLE;
  vpServoNMPC task(cfg);
  const nmpcLoopResult r = nmpcRunClosedLoop(task, nmpcLoopOptions());
  EXPECT_EQ(r.nanCommands, 0);
  EXPECT_EQ(r.fallbacks, 0);
  EXPECT_LT(r.finalRangeError, 0.05);
  EXPECT_GT(r.maxSpeed, 4.0);
  EXPECT_LT(r.maxPitchDeg, 35.0);
  EXPECT_GE(r.inBoundFraction, 0.98);
  EXPECT_LT(r.overshoot, 0.1);
  EXPECT_GE(task.getLastSolveSummary().continuityDefect, 0.0);
}

TEST(NMPCMultipleShooting, SwitchingTranscriptionAndBadWeightAreHandled)
{
  vpServoNMPCConfig cfg = nmpcTestConfig();
  cfg.continuityWeight = 0;
  EXPECT_THROW(vpServoNMPC{cfg}, vpServoException);
  cfg.continuityWeight = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(vpServoNMPC{cfg}, vpServoException);
  cfg = nmpcTestConfig();
  cfg.shooting = static_cast<vpServoNMPCConfig::vpShootingType>(7);
  EXPECT_THROW(vpServoNMPC{cfg}, vpServoException);

  // Switching a live task between transcriptions: the plan restarts from hover, commands stay finite, and the
  // summary reports a defect only for multiple shooting.
  vpServoNMPC task(nmpcTestConfig());
  vpColVector n(3, 0.0), v(3, 0.0);
  n[2] = 1;
  const vpQuaternionVector q(0, 0, 0, 1);
  task.computeControlLawFromBearing(n, 10.0, v, q);
  EXPECT_EQ(task.getLastSolveSummary().continuityDefect, 0.0);
  vpServoNMPCConfig ms = task.getConfig();
  ms.shooting = vpServoNMPCConfig::SHOOTING_MULTIPLE;
  task.setConfig(ms);
  for (int i = 0; i < 3; ++i) {
    const vpColVector u = task.computeControlLawFromBearing(n, 10.0, v, q);
    for (unsigned j = 0; j < 4; ++j)
      ASSERT_TRUE(std::isfinite(u[j]));
  }
  EXPECT_GT(task.getLastSolveSummary().continuityDefect, 0.0);
  EXPECT_EQ(task.getPredictedStates().getRows(), ms.horizon + 1);
}

TEST(NMPCMultipleShooting, WarmStatesFollowANewTargetVelocity)
{
  // Solve to convergence, then change the target velocity: the next solve starts from the kept states corrected for
  // the new velocity, so its initial cost must be the cost of the same controls rolled out with the new model (as
  // if the states had been recomputed), not a cost inflated by k dt |dv_T| continuity defects.
  const int N = 20;
  OcpSettings s = approachSettings(N);
  s.model.vT = Vec3(0.5, 0, 0);
  const State x0 = approachState();
  OcpSolver solver;
  const SolveReport first = solveFromHover(solver, s, x0, 100);
  ASSERT_TRUE(first.usable);
  ASSERT_LT(first.maxDefect, 0.01);
  const std::vector<double> U = solver.controls();

  s.model.vT = Vec3(-1.0, 2.0, 0.5);
  solver.setup(s, kLo, kHi, 1, 10.0);
  const double rolledOut = solver.cost(x0, U); // single-shooting cost of the same controls, new model
  const SolveReport second = solver.solve(x0);
  // The kept states carry the converged defects (< 0.01): their continuity rows add at most N * 9 * (w 0.01)^2 / 2.
  EXPECT_NEAR(second.initialCost, rolledOut, 0.05 * rolledOut + 10.0);
  // Without the correction the rho rows alone would start at 1/2 w^2 sum_k (k dt |dv_T|)^2.
  double uncorrected = 0;
  for (int k = 1; k <= N; ++k)
    uncorrected += 0.5 * s.sDefect * s.sDefect * std::pow(k * s.model.dt * Vec3(-1.5, 2.0, 0.5).norm(), 2);
  EXPECT_LT(second.initialCost, 1e-3 * uncorrected);
}

TEST(NMPCMultipleShooting, JumpInTheMeasurementRestartsFromTheRollout)
{
  // After a converged solve the measured state jumps (a noisy or late measurement): keeping the states would start
  // with a large first-stage continuity defect; the solve must start from the rollout of the same controls instead,
  // whose cost is the single-shooting cost of those controls from the new state.
  const OcpSettings s = approachSettings(20);
  const State x0 = approachState();
  OcpSolver solver;
  ASSERT_TRUE(solveFromHover(solver, s, x0, 100).usable);
  const std::vector<double> U = solver.controls();

  State jumped = x0;
  jumped.v += Vec3(-3.0, 2.0, 1.0);
  solver.setup(s, kLo, kHi, 1, 10.0);
  const double rolledOut = solver.cost(jumped, U);
  const SolveReport rep = solver.solve(jumped);
  EXPECT_LE(rep.initialCost, rolledOut * (1 + 1e-9));
  // The kept states would have started with the velocity jump as a first-stage defect: 1/2 w^2 |dv|^2.
  EXPECT_LT(rolledOut, 0.5 * s.sDefect * s.sDefect * 14.0) << "the jump must make the kept states the worse start";
}
