// The stage-wise solver of vpServoNMPCCamera (CameraLM, vpNMPCCameraOcp.h) against independent truths: the dense
// horizon Jacobian of CameraHorizonCost (itself checked against finite differences in testServoNMPCCamera) with
// Eigen's dense LDL^T of the damped normal equations, ceres::Solve() on the same rows, and a count of the heap
// allocations of a warm-started solve.
#include "vpNMPCCameraOcp.h"

#include "nmpcAllocationCounter.h"
#include "nmpcCameraHinges.h"
#include "nmpcDenseStep.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace vpNMPCCameraInternal;

namespace {
//! Unit tangent basis of the sphere at n (any orthonormal pair orthogonal to n).
Eigen::Matrix<double, 3, 2> tangentBasis(const Vec3 &n)
{
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = (a - a.dot(n) * n).normalized(), e2 = n.cross(e1);
  Eigen::Matrix<double, 3, 2> N;
  N << e1, e2;
  return N;
}

/*!
  A 4-point problem with the image-bound and distance hinges active along the horizon: points near the border of a
  narrow bound and near the distance bound (random), or the default weights with the target turned by 150 degrees
  about the optical axis (the first solve of the example, far from the goal).
*/
CameraProblem settings(std::mt19937 &g, int N, bool hinges)
{
  std::uniform_real_distribution<double> u(-1, 1);
  CameraProblem s;
  s.N = N;
  s.dt = 0.04;
  if (hinges) {
    nmpcSetHingeWeights(s);
    for (int j = 0; j < 6; ++j)
      s.xiPrev[j] = 0.3 * u(g);
  } else {
    s.sTangent = std::sqrt(2.0);
    s.sRange = std::sqrt(2.0);
    s.terminal = std::sqrt(10.0);
    s.sImage = s.sDist = std::sqrt(2e5);
    s.sEffort = Vec6::Constant(std::sqrt(0.04));
    s.sChange = Vec6::Constant(1.0);
    s.xMin = -310.0 / 600;
    s.xMax = 310.0 / 600;
    s.yMin = -230.0 / 600;
    s.yMax = 230.0 / 600;
    s.rMin = 0.2;
  }
  const double c = std::cos(150 * M_PI / 180), sn = std::sin(150 * M_PI / 180);
  const double L = 0.1, corner[4][2] = {{-L, -L}, {L, -L}, {L, L}, {-L, L}};
  for (int i = 0; i < 4; ++i) {
    PointRef r;
    const Vec3 goal(corner[i][0], corner[i][1], 1.0);
    if (hinges)
      r.p0 = Vec3(0.3 * u(g), 0.3 * u(g), 0.6 + 0.2 * u(g));
    else
      r.p0 = Vec3(c * goal.x() - sn * goal.y(), sn * goal.x() + c * goal.y(), 1.0);
    r.nStar = hinges ? Vec3(0.2 * u(g), 0.2 * u(g), 1.0).normalized() : goal.normalized();
    r.NStar = tangentBasis(r.nStar);
    r.fallback = r.NStar.col(0);
    r.rStar = hinges ? 0.8 + 0.2 * u(g) : goal.norm();
    s.points.push_back(r);
  }
  prepareInputFactor(s);
  return s;
}

std::vector<double> randomTwists(int N, std::mt19937 &g, double scale)
{
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> U(static_cast<size_t>(6 * N));
  for (double &v : U)
    v = scale * u(g);
  return U;
}
} // namespace

TEST(NMPCCameraLM, StepGradientAndColumnNormsEqualTheDenseNormalEquations)
{
  std::mt19937 g(3);
  for (bool hinges : {true, false})
    for (int N : {1, 2, 5, 10, 20}) {
      const CameraProblem s = settings(g, N, hinges);
      const std::vector<double> U = randomTwists(N, g, 0.8);
      // Truth: the dense Jacobian of the solver rows and Eigen's dense solve.
      CameraHorizonCost cost(&s);
      const int n = 6 * N;
      nmpcDenseStep t;
      ASSERT_TRUE(nmpcDenseDampedStep(cost, U, t));
      const Eigen::VectorXd &r = t.r, &gr = t.gradient, &du = t.du;

      CameraLM lm;
      lm.resize(N);
      ASSERT_TRUE(lm.linearize(s, U.data()));
      EXPECT_NEAR(lm.linearizedCost(), 0.5 * r.squaredNorm(), 1e-12 * r.squaredNorm());
      EXPECT_NEAR(lm.cost(s, U.data()), 0.5 * r.squaredNorm(), 1e-12 * r.squaredNorm());
      std::vector<double> step(static_cast<size_t>(n));
      double dec = 0;
      ASSERT_TRUE(lm.dampedStep(t.damping.data(), step.data(), dec));
      nmpcExpectSameStep(lm, step, dec, t, N);
      // The forward-sensitivity directional derivative is the same gradient.
      EXPECT_NEAR(lm.directionalDerivative(s, U.data(), du.data()), gr.dot(du), 1e-8 * (1 + std::abs(gr.dot(du))));
    }
}

TEST(NMPCCameraLM, SolveMatchesCeresOnTheDenseBlock)
{
  // The same iteration as ceres::Solve() (Levenberg-Marquardt, Jacobi scaling, bounds, projected line search) on
  // CameraHorizonCost with the options of CameraOcpSolver::setup(): same iterate up to rounding, same iteration count,
  // from zero twists and from random plans, with twist bounds that the solution reaches.
  std::mt19937 g(11);
  int atBound = 0;
  for (bool hinges : {true, false})
    for (int N : {5, 10, 20})
      for (int trial = 0; trial < 2; ++trial) {
        CameraProblem s = settings(g, N, hinges);
        const Vec6 xiMax = hinges ? Vec6::Constant(0.3) : (Vec6() << 0.5, 0.5, 0.5, 1, 1, 1).finished();
        s.xiMax = xiMax;
        const std::vector<double> U0 =
            trial == 0 ? std::vector<double>(static_cast<size_t>(6 * N), 0.0) : randomTwists(N, g, 0.25);
        CameraOcpSolver solvers[2];
        CameraSolveReport reports[2];
        for (int v = 0; v < 2; ++v) {
          CameraSolverOptions o;
          o.maxIterations = 10;
          o.maxTime = 10.0;
          o.structuredSolve = v == 1;
          solvers[v].setup(s, o);
          solvers[v].controls() = U0;
          reports[v] = solvers[v].solve();
        }
        const CameraSolveReport &rc = reports[0], &rl = reports[1];
        const std::string what =
            "N " + std::to_string(N) + (hinges ? " hinges" : " rot150") + " trial " + std::to_string(trial);
        ASSERT_TRUE(rc.usable) << what;
        ASSERT_TRUE(rl.usable) << what;
        EXPECT_EQ(rl.termination, rc.termination) << what << ": " << rl.message << " / " << rc.message;
        EXPECT_EQ(rl.iterations, rc.iterations) << what;
        EXPECT_NEAR(rl.initialCost, rc.initialCost, 1e-10 * rc.initialCost) << what;
        EXPECT_NEAR(rl.finalCost, rc.finalCost, 1e-6 * rc.finalCost) << what;
        EXPECT_LT(rl.finalCost, rl.initialCost) << what;
        const std::vector<double> &a = solvers[1].controls(), &b = solvers[0].controls();
        for (size_t j = 0; j < a.size(); ++j) {
          const double lim = xiMax[static_cast<int>(j % 6)];
          EXPECT_NEAR(a[j], b[j], 1e-5 * (1 + std::abs(b[j]))) << what << " u " << j;
          EXPECT_LE(std::abs(a[j]), lim);
          atBound += std::abs(a[j]) == lim;
        }
      }
  EXPECT_GT(atBound, 0) << "the twist bounds must be active somewhere for this test";
}

TEST(NMPCCameraLM, WarmStartedSolveDoesNotAllocate)
{
  std::mt19937 g(5);
  for (int N : {10, 20, 40}) {
    CameraProblem s = settings(g, N, false);
    s.xiMax = (Vec6() << 0.5, 0.5, 0.5, 1, 1, 1).finished();
    CameraLM lm;
    lm.resize(N);
    vpNMPCLevenbergMarquardt::StagewiseLMOptions o;
    std::vector<double> U(static_cast<size_t>(6 * N), 0.0);
    lm.solve(s, U.data(), o); // cold solve
    // Shift the plan and move the points by the first twist, as one control period does, then solve again and count.
    Pose E = expSE3(Eigen::Map<const Vec6>(U.data()), s.dt);
    for (PointRef &p : s.points)
      p.p0 = E.R.transpose() * (p.p0 - E.t);
    s.xiPrev = Eigen::Map<const Vec6>(U.data());
    std::copy(U.begin() + 6, U.end(), U.begin());
    nmpcAllocations a;
    const vpNMPCLevenbergMarquardt::StagewiseLMSummary sum = lm.solve(s, U.data(), o);
    const long n = a.stop();
    nmpcExpectAllocationFreeSolve(sum, vpNMPCLevenbergMarquardt::StagewiseLMTermination::Failure, n, N);
  }
  nmpcExpectCounterSeesAllocations();
}
