// The stage-wise single-shooting solver (vpNMPCHorizonLM.h) against independent truths: the dense horizon Jacobian of
// HorizonCost (itself checked against finite differences in testNMPCModel) with Eigen's dense LDL^T of the damped
// normal equations, ceres::Solve() on the same problem, and a count of the heap allocations of a warm-started solve.
#include "vpNMPCHorizonLM.h"
#include "vpNMPCModel.h"
#include "vpNMPCOcp.h"

#include "nmpcAllocationCounter.h"
#include "nmpcDenseStep.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace vpNMPCInternal;

namespace {
const Vec4 kMin(2, -3, -3, -1.5), kMax(20, 3, 3, 1.5);

// A horizon with active penalties: target prediction with its tilt / thrust references, drag, a narrow image bound
// (visibility rows active) and the TTC or distance rows active.
OcpProblem settings(int N, Constraint con)
{
  OcpProblem s;
  s.N = N;
  s.model.vT = Vec3(0.5, 0.2, 0);
  s.model.drag = Vec3(0.1, 0.1, 0.05);
  s.constraint = con;
  s.rMin = 7.0;
  s.tcMin = 0.5;
  s.xMin = -0.05;
  s.xMax = 0.03;
  s.yMin = -0.05;
  s.yMax = 0.2;
  s.pRef.assign(static_cast<size_t>(N), Vec3(2, 0, 0));
  s.sPos = Vec3(1, 1, std::sqrt(20.0));
  s.sVis = std::sqrt(3e5);
  s.sTtc = s.sDist = std::sqrt(500.0);
  s.sTiltLimit = 1e4;
  s.uMin = kMin;
  s.uMax = kMax;
  for (int k = 0; k <= N; ++k) {
    s.targetVel.push_back(Vec3(0.5 + 0.05 * k, 0.2 - 0.02 * k, 0.01 * k));
    if (k < N) {
      s.targetStep.push_back(s.model.dt * s.targetVel.back());
      s.tiltRefT.push_back(expSO3(Vec3(0.02 * k, -0.05, 0.01)).transpose());
      s.thrustRef.push_back(vpStandardGravity + 0.1 * k);
    }
  }
  return s;
}

State startState()
{
  State x0;
  x0.v = Vec3(3, 0.5, -0.2);
  x0.R = expSO3(Vec3(0.1, 0.15, 0.05));
  x0.rho = Vec3(9, 1, -1);
  return x0;
}

std::vector<double> randomControls(int N, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> d(-1, 1);
  std::vector<double> U;
  for (int k = 0; k < N; ++k)
    for (double v : {vpStandardGravity + 3 * d(rng), 1.0 * d(rng), 1.0 * d(rng), 0.5 * d(rng)})
      U.push_back(v);
  return U;
}

//! The options of OcpSolver::setup() in these tests: the stage-wise solver or ceres::Solve().
OcpSolverOptions options(bool structured)
{
  OcpSolverOptions o;
  o.maxIterations = 10;
  o.maxTime = 10.0;
  o.structuredSolve = structured;
  return o;
}
} // namespace

TEST(NMPCHorizonLM, StepGradientAndColumnNormsEqualTheDenseNormalEquations)
{
  std::mt19937 rng(7);
  for (Constraint con : {Constraint::Ttc, Constraint::Distance})
    for (int N : {1, 5, 20}) {
      const OcpProblem s = settings(N, con);
      const State x0 = startState();
      const std::vector<double> U = randomControls(N, rng);
      const int n = 4 * N;
      // Truth: the dense Jacobian of the horizon cost and Eigen's dense solve.
      HorizonCost cost(&s, &x0);
      nmpcDenseStep t;
      ASSERT_TRUE(nmpcDenseDampedStep(cost, U, t));
      const Eigen::VectorXd &r = t.r, &g = t.gradient, &du = t.du;

      HorizonLM lm;
      lm.resize(N);
      ASSERT_TRUE(lm.linearize(s, x0, U.data()));
      EXPECT_NEAR(lm.linearizedCost(), 0.5 * r.squaredNorm(), 1e-12 * r.squaredNorm());
      std::vector<double> step(static_cast<size_t>(n));
      double dec = 0;
      ASSERT_TRUE(lm.dampedStep(t.damping.data(), step.data(), dec));
      nmpcExpectSameStep(lm, step, dec, t, N);
      // The forward-sensitivity directional derivative is the same gradient.
      EXPECT_NEAR(lm.directionalDerivative(s, x0, U.data(), du.data()), g.dot(du), 1e-8 * (1 + std::abs(g.dot(du))));
    }
}

TEST(NMPCHorizonLM, SolveMatchesCeresOnTheDenseBlock)
{
  // The same iteration as ceres::Solve() (Levenberg-Marquardt, Jacobi scaling, bounds, projected line search) on
  // HorizonCost with the options of OcpSolver::setup(): same iterate up to rounding, same iteration count.
  std::mt19937 rng(11);
  for (Constraint con : {Constraint::Ttc, Constraint::Distance})
    for (int N : {5, 20}) {
      const OcpProblem s = settings(N, con);
      const State x0 = startState();
      for (int trial = 0; trial < 2; ++trial) {
        std::vector<double> U0(static_cast<size_t>(4 * N));
        if (trial == 0)
          for (int k = 0; k < N; ++k) // hover start, far from the optimum
            Eigen::Map<Vec4>(U0.data() + 4 * k) = Vec4(vpStandardGravity, 0, 0, 0);
        else
          U0 = randomControls(N, rng);

        OcpSolver ceresSolver;
        ceresSolver.setup(s, options(false));
        ceresSolver.setControls(U0);
        const SolveReport rc = ceresSolver.solve(x0);

        OcpSolver lmSolver;
        lmSolver.setup(s, options(true));
        lmSolver.setControls(U0);
        const SolveReport rl = lmSolver.solve(x0);

        ASSERT_TRUE(rc.usable);
        ASSERT_TRUE(rl.usable);
        EXPECT_EQ(rl.termination, rc.termination) << rl.message << " / " << rc.message;
        EXPECT_EQ(rl.iterations, rc.iterations) << "N " << N << " trial " << trial;
        EXPECT_NEAR(rl.initialCost, rc.initialCost, 1e-10 * rc.initialCost);
        EXPECT_NEAR(rl.finalCost, rc.finalCost, 1e-6 * rc.finalCost);
        EXPECT_LT(rl.finalCost, rl.initialCost);
        const std::vector<double> &a = lmSolver.controls(), &b = ceresSolver.controls();
        for (size_t j = 0; j < a.size(); ++j) {
          EXPECT_NEAR(a[j], b[j], 1e-5 * (1 + std::abs(b[j]))) << "N " << N << " trial " << trial << " u " << j;
          EXPECT_GE(a[j], kMin[static_cast<int>(j % 4)]);
          EXPECT_LE(a[j], kMax[static_cast<int>(j % 4)]);
        }
      }
    }
}

TEST(NMPCHorizonLM, BoundsHoldAndTheFirstSolveFromHoverMovesTowardsTheTarget)
{
  // Narrow bounds that the unconstrained optimum violates: every control within them, exactly.
  const int N = 20;
  OcpProblem s = settings(N, Constraint::Ttc);
  const Vec4 lo(8, -0.2, -0.2, -0.1), hi(12, 0.2, 0.2, 0.1);
  s.uMin = lo;
  s.uMax = hi;
  OcpSolver solver;
  solver.setup(s, options(true));
  solver.setControls(Vec4(vpStandardGravity, 0, 0, 0));
  const SolveReport rep = solver.solve(startState());
  ASSERT_TRUE(rep.usable);
  EXPECT_LT(rep.finalCost, 0.9 * rep.initialCost);
  int atBound = 0;
  for (size_t j = 0; j < solver.controls().size(); ++j) {
    const double u = solver.controls()[j];
    const int i = static_cast<int>(j % 4);
    EXPECT_GE(u, lo[i]);
    EXPECT_LE(u, hi[i]);
    atBound += u == lo[i] || u == hi[i];
  }
  EXPECT_GT(atBound, 0) << "the bounds must be active for this test";
}

TEST(NMPCHorizonLM, WarmStartedSolveDoesNotAllocate)
{
  for (int N : {10, 20, 40}) {
    const OcpProblem s = settings(N, Constraint::Ttc);
    HorizonLM lm;
    lm.resize(N);
    std::vector<double> U(static_cast<size_t>(4 * N));
    for (int k = 0; k < N; ++k)
      Eigen::Map<Vec4>(U.data() + 4 * k) = Vec4(vpStandardGravity, 0, 0, 0);
    vpNMPCLevenbergMarquardt::StagewiseLMOptions o;
    State x0 = startState();
    lm.solve(s, x0, U.data(), o); // cold solve
    // Shift the plan and move the state a little, as one control period does, then solve again and count.
    std::copy(U.begin() + 4, U.end(), U.begin());
    x0.rho -= 0.05 * x0.v;
    nmpcAllocations a;
    const vpNMPCLevenbergMarquardt::StagewiseLMSummary sum = lm.solve(s, x0, U.data(), o);
    const long n = a.stop();
    nmpcExpectAllocationFreeSolve(sum, vpNMPCLevenbergMarquardt::StagewiseLMTermination::Failure, n, N);
  }
  nmpcExpectCounterSeesAllocations();
}

TEST(NMPCHorizonLM, FailedStagewiseStepFallsBackToCeres)
{
  // A stage-wise solve that fails (forced here, as a stage block that is not positive definite would) is handed to
  // ceres::Solve() from the same warm start: the result is exactly that of the reference solver, and it is reported.
  const int N = 20;
  const OcpProblem s = settings(N, Constraint::Ttc);
  const State x0 = startState();
  std::vector<double> U0(static_cast<size_t>(4 * N));
  for (int k = 0; k < N; ++k)
    Eigen::Map<Vec4>(U0.data() + 4 * k) = Vec4(vpStandardGravity, 0, 0, 0);

  OcpSolver reference;
  reference.setup(s, options(false));
  reference.setControls(U0);
  const SolveReport rr = reference.solve(x0);

  OcpSolver failing;
  OcpSolverOptions forced = options(true);
  forced.forceStagewiseFailure = true;
  failing.setup(s, forced);
  failing.setControls(U0);
  const SolveReport rf = failing.solve(x0);

  ASSERT_TRUE(rr.usable);
  EXPECT_FALSE(rr.ceresFallback);
  ASSERT_TRUE(rf.usable);
  EXPECT_TRUE(rf.ceresFallback);
  EXPECT_FALSE(rf.stagewiseMessage.empty());
  EXPECT_EQ(rf.iterations, rr.iterations);
  EXPECT_EQ(rf.finalCost, rr.finalCost);
  EXPECT_EQ(failing.controls(), reference.controls());
  EXPECT_LT(rf.finalCost, 0.9 * rf.initialCost); // the fallback did solve

  // Without the failure the stage-wise solver keeps its own result and reports no fallback.
  failing.setup(s, options(true));
  failing.setControls(U0);
  const SolveReport rs = failing.solve(x0);
  ASSERT_TRUE(rs.usable);
  EXPECT_FALSE(rs.ceresFallback);
  EXPECT_NEAR(rs.finalCost, rr.finalCost, 1e-6 * rr.finalCost);
}
