// The terms of the optimal control problem (vpNMPCTerms.h), each against central finite differences of its own
// residual: its Jacobian w.r.t. the error state of x_k and the input u_{k-1} on random states (half of them with the
// term's hinge moved next to its kink), and its rows inside the horizon block w.r.t. the controls. Then the per-term
// costs vpServoNMPCSummary reports after a solve.
#include "nmpcCostEvaluation.h"
#include "vpNMPCOcp.h"

#include <visp3/nmpc/vpServoNMPC.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

using namespace vpNMPCInternal;

namespace {
using Vec9 = Eigen::Matrix<double, 9, 1>;

OcpProblem baseSettings(int N)
{
  OcpProblem s;
  s.N = N;
  s.model.vT = Vec3(0.5, 0.2, 0);
  s.model.drag = Vec3(0.1, 0.1, 0.05);
  for (int k = 0; k < N; ++k)
    s.pRef.push_back(Vec3(2 + 0.1 * k, 0.2, -0.1));
  // Distinct square-rooted weights, so that a weight missing from a Jacobian shows.
  s.sPos = Vec3(1, 2, 3);
  s.sVel = Vec3(0.5, 0.7, 0.9);
  s.sTilt = 2;
  s.sPerc = 1.5;
  s.sVis = 3;
  s.sTtc = 2;
  s.sDist = 2.5;
  s.sTiltLimit = 3;
  s.sThrust = 0.7;
  s.sRate = Vec3(0.4, 0.5, 0.6);
  s.terminal = 1.7;
  s.vRef = Vec3(0.1, -0.1, 0.05);
  s.tcMin = 1.0;
  s.rMin = 3.0;
  s.tiltMax = 0.3;
  s.xMin = -0.3;
  s.xMax = 0.3;
  s.yMin = -0.2;
  s.yMax = 0.2;
  return s;
}

// A state with the target roughly ahead of the camera (so that the image terms are exercised), random otherwise.
State randomState(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> d(-1, 1);
  State x;
  x.v = Vec3(3 * d(rng), 2 * d(rng), d(rng));
  x.R = expSO3(Vec3(0.5 * d(rng), 0.5 * d(rng), 0.3 * d(rng)));
  x.rho = x.R * Vec3(5 + 2 * d(rng), 1.5 * d(rng), d(rng));
  return x;
}
Vec4 randomInput(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> d(-1, 1);
  return Vec4(vpStandardGravity + 5 * d(rng), 3 * d(rng), 3 * d(rng), 1.5 * d(rng));
}

// Bearing in the yaw-only virtual camera, written from its definition (doc/design.md).
Vec3 virtualBearingOf(const ModelParams &p, const State &x)
{
  const double psi = std::atan2(x.R(1, 0), x.R(0, 0));
  const Mat3 Rz = Eigen::AngleAxisd(psi, Vec3::UnitZ()).toRotationMatrix();
  return p.R_BC.transpose() * (Rz.transpose() * (x.rho - x.R * p.p_BC)).normalized();
}

// Moves the bounds so that both image-bound hinges (x upper, y lower) have argument g0 at bearing n.
void imageBoundAt(OcpProblem &s, const Vec3 &n, double g0)
{
  if (n.z() < 0.05)
    return;
  s.xMax = (n.x() - g0) / n.z(); // g = n_x - x_max n_z
  s.xMin = s.xMax - 1;
  s.yMin = (n.y() + g0) / n.z(); // g = y_min n_z - n_y
  s.yMax = s.yMin + 1;
}

struct TermCase
{
  std::string name;  // the term's name (termSlots(), vpServoNMPCSummary)
  std::string label; // test name
  void (*configure)(OcpProblem &s, int N);
  // Moves the term's hinge argument to g0 at (k, x, u); nullptr: the term has no hinge.
  void (*nearKink)(OcpProblem &s, int k, const State &x, const Vec4 &u, double g0);
  double gLo, gHi; // range of g0: around the kink(s) of the activation
};

// gtest prints a failing parameter with this (instead of its bytes).
void PrintTo(const TermCase &c, std::ostream *os)
{
  *os << c.label;
}

void noChange(OcpProblem &, int) {}

std::vector<TermCase> termCases()
{
  std::vector<TermCase> c;
  c.push_back({"position", "position", noChange, nullptr, 0, 0});
  c.push_back({"velocity", "velocity", noChange, nullptr, 0, 0});
  c.push_back({"velocity", "velocity_target_prediction",
               [](OcpProblem &s, int N) {
                 for (int k = 0; k <= N; ++k) {
                   s.targetVel.push_back(Vec3(0.5 + 0.3 * k, 0.2 - 0.1 * k, 0.05 * k));
                   if (k < N)
                     s.targetStep.push_back(s.model.dt * s.targetVel.back());
                 }
               },
               nullptr, 0, 0});
  c.push_back({"tilt", "tilt", noChange, nullptr, 0, 0});
  c.push_back({"tilt", "tilt_reference",
               [](OcpProblem &s, int N) {
                 for (int k = 0; k < N; ++k)
                   s.tiltRefT.push_back(expSO3(Vec3(0.1 * k, -0.2, 0.05)).transpose());
               },
               nullptr, 0, 0});
  c.push_back({"perception", "perception", noChange, nullptr, 0, 0});
  c.push_back({"visibility", "visibility", noChange,
               [](OcpProblem &s, int, const State &x, const Vec4 &, double g0) {
                 Vec3 n;
                 double r;
                 featureOf(s.model, x, n, r);
                 imageBoundAt(s, n, g0);
               },
               -0.05, 0.05});
  c.push_back({"virtual_visibility", "virtual_visibility",
               [](OcpProblem &s, int) { s.visibility = Visibility::Virtual; },
               [](OcpProblem &s, int, const State &x, const Vec4 &, double g0) {
                 imageBoundAt(s, virtualBearingOf(s.model, x), g0);
               },
               -0.05, 0.05});
  c.push_back({"ttc", "ttc", noChange,
               [](OcpProblem &s, int k, const State &x, const Vec4 &u, double g0) {
                 // g = n^T v_C - r / tcMin; a target velocity change along the world bearing d changes n^T v_C by -d.
                 const ModelParams &p = s.model;
                 Vec3 n;
                 double r;
                 featureOf(p, x, n, r);
                 const Vec3 vRel = x.v - s.targetVelocity(k);
                 const Vec3 w = u.tail<3>();
                 const Vec3 vC = p.R_BC.transpose() * (x.R.transpose() * vRel + w.cross(p.p_BC));
                 const double g = n.dot(vC) - r / s.tcMin;
                 s.model.vT += (g - g0) * (x.R * p.R_BC * n);
               },
               -1.0, 1.0}); // kinks at -a and a, a = epsTtc = 0.5
  c.push_back({"distance", "distance", [](OcpProblem &s, int) { s.constraint = Constraint::Distance; },
               [](OcpProblem &s, int, const State &x, const Vec4 &, double g0) {
                 Vec3 n;
                 double r;
                 featureOf(s.model, x, n, r);
                 s.rMin = r + g0; // g = rMin - r
               },
               -0.03, 0.03});
  c.push_back({"safety_distance", "safety_distance", [](OcpProblem &s, int) { s.sSafety = 1.8; },
               [](OcpProblem &s, int, const State &x, const Vec4 &, double g0) {
                 Vec3 n;
                 double r;
                 featureOf(s.model, x, n, r);
                 s.rMin = r + g0 - s.safetyMargin; // g = rMin + margin - r
               },
               -0.02, 0.07}); // kinks at 0 and eps = 0.05
  c.push_back({"tilt_limit", "tilt_limit", noChange,
               [](OcpProblem &s, int, const State &x, const Vec4 &, double g0) {
                 const double tilt = std::atan2(std::hypot(x.R(0, 2), x.R(1, 2)), x.R(2, 2));
                 s.tiltMax = tilt - g0; // g = tilt - tiltMax
               },
               -0.01, 0.03}); // kinks at 0 and eps = 0.02
  c.push_back({"thrust", "thrust", noChange, nullptr, 0, 0});
  c.push_back({"thrust", "thrust_reference",
               [](OcpProblem &s, int N) {
                 for (int k = 0; k < N; ++k)
                   s.thrustRef.push_back(vpStandardGravity + 0.5 * k);
               },
               nullptr, 0, 0});
  c.push_back({"rates", "rates", noChange, nullptr, 0, 0});
  return c;
}

TermSlot slotOf(const OcpProblem &s, const std::string &name)
{
  for (const TermSlot &t : termSlots(s))
    if (t.name != nullptr && name == t.name)
      return t;
  return TermSlot();
}

double tolerance(double ana)
{
  return 2e-4 * (1 + std::abs(ana));
}

class NMPCTermJacobian : public ::testing::TestWithParam<TermCase>
{
};

TEST_P(NMPCTermJacobian, StateAndInputJacobiansMatchCentralDifferences)
{
  const TermCase &tc = GetParam();
  const int N = 6;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> stage(1, N);
  int activeTrials = 0, nonzeroEntries = 0;
  const int trials = 40;
  for (int t = 0; t < trials; ++t) {
    OcpProblem s = baseSettings(N);
    tc.configure(s, N);
    const State x = randomState(rng);
    const Vec4 u = randomInput(rng);
    const int k = stage(rng);
    if (tc.nearKink && t % 2 == 1)
      tc.nearKink(s, k, x, u, std::uniform_real_distribution<double>(tc.gLo, tc.gHi)(rng));
    const TermSlot slot = slotOf(s, tc.name);
    ASSERT_GT(slot.rows, 0) << tc.name << " is not a term of these settings";
    const bool input = slot.row >= kStateRows;

    std::array<double, kStageRows> r, rp, rm;
    StageJacobian J;
    evaluateStage(s, k, x, u, r.data(), &J);
    bool active = false;
    for (int i = 0; i < slot.rows; ++i)
      active = active || r[static_cast<size_t>(slot.row + i)] != 0;
    activeTrials += active;

    const double h = 1e-6;
    for (int j = 0; j < 9; ++j) {
      const Vec9 e = h * Vec9::Unit(j);
      evaluateStage(s, k, boxplus(x, e), u, rp.data(), nullptr);
      evaluateStage(s, k, boxplus(x, -e), u, rm.data(), nullptr);
      for (int i = 0; i < slot.rows; ++i) {
        const size_t row = static_cast<size_t>(slot.row + i);
        const double num = (rp[row] - rm[row]) / (2 * h);
        const double ana = input ? 0.0 : J.G(slot.row + i, j);
        nonzeroEntries += ana != 0;
        EXPECT_NEAR(num, ana, tolerance(ana)) << tc.label << " trial " << t << " row " << i << " state column " << j;
      }
    }
    for (int j = 0; j < 4; ++j) {
      const Vec4 e = h * Vec4::Unit(j);
      evaluateStage(s, k, x, u + e, rp.data(), nullptr);
      evaluateStage(s, k, x, u - e, rm.data(), nullptr);
      for (int i = 0; i < slot.rows; ++i) {
        const size_t row = static_cast<size_t>(slot.row + i);
        const double num = (rp[row] - rm[row]) / (2 * h);
        const double ana = input ? J.Hu(slot.row - kStateRows + i, j) : J.H(slot.row + i, j);
        nonzeroEntries += ana != 0;
        EXPECT_NEAR(num, ana, tolerance(ana)) << tc.label << " trial " << t << " row " << i << " input column " << j;
      }
    }
  }
  EXPECT_GT(nonzeroEntries, 0) << "the test must exercise the term";
  if (tc.nearKink) {
    EXPECT_GE(activeTrials, trials / 4) << "the hinge must be active in part of the trials";
  }
}

INSTANTIATE_TEST_SUITE_P(AllTerms, NMPCTermJacobian, ::testing::ValuesIn(termCases()),
                         [](const ::testing::TestParamInfo<TermCase> &info) { return info.param.label; });

// The term's rows inside the horizon block, against central differences w.r.t. the controls.
class NMPCTermInHorizon : public ::testing::TestWithParam<TermCase>
{
};

TEST_P(NMPCTermInHorizon, RowsMatchCentralDifferences)
{
  const TermCase &tc = GetParam();
  const int N = 4;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> d(-1, 1);
  const double h = 1e-6;
  int nonzero = 0;
  for (int t = 0; t < 4; ++t) {
    OcpProblem s = baseSettings(N);
    tc.configure(s, N);
    const State x0 = randomState(rng);
    std::vector<double> U;
    for (int k = 0; k < N; ++k) {
      const Vec4 u(vpStandardGravity + 2 * d(rng), 0.5 * d(rng), 0.5 * d(rng), 0.3 * d(rng));
      U.insert(U.end(), u.data(), u.data() + 4);
    }
    std::vector<State> xs(N + 1);
    xs[0] = x0;
    for (int k = 0; k < N; ++k)
      stageStep(s, k, xs[static_cast<size_t>(k)], Eigen::Map<const Vec4>(U.data() + 4 * k),
                xs[static_cast<size_t>(k + 1)]);
    if (tc.nearKink && t % 2 == 1) // the hinge of stage 2 next to its kink
      tc.nearKink(s, 2, xs[2], Eigen::Map<const Vec4>(U.data() + 4), 0.5 * (tc.gLo + tc.gHi));
    const TermSlot slot = slotOf(s, tc.name);
    ASSERT_GT(slot.rows, 0);

    HorizonCost cost(&s, &x0);
    const int m = kStageRows * N, n = 4 * N;
    std::vector<double> r(m), J(static_cast<size_t>(m * n)), rp(m), rm(m);
    const double *par[1] = {U.data()};
    double *jac[1] = {J.data()};
    ASSERT_TRUE(cost.Evaluate(par, r.data(), jac));
    for (int j = 0; j < n; ++j) {
      ASSERT_TRUE(nmpcEvaluateAround(cost, U, static_cast<size_t>(j), h, rp, rm));
      for (int k = 0; k < N; ++k)
        for (int i = 0; i < slot.rows; ++i) {
          const size_t row = static_cast<size_t>(kStageRows * k + slot.row + i);
          const double num = (rp[row] - rm[row]) / (2 * h),
                       ana = J[row * static_cast<size_t>(n) + static_cast<size_t>(j)];
          nonzero += ana != 0;
          EXPECT_NEAR(num, ana, tolerance(ana)) << tc.label << " stage " << k + 1 << " row " << i << " control " << j;
        }
    }
  }
  EXPECT_GT(nonzero, 0) << "the test must exercise the term";
}

INSTANTIATE_TEST_SUITE_P(AllTerms, NMPCTermInHorizon, ::testing::ValuesIn(termCases()),
                         [](const ::testing::TestParamInfo<TermCase> &info) { return info.param.label; });
} // namespace

// The stage layout comes from the term list: every row belongs to exactly one slot, in order.
TEST(NMPCTerms, SlotsTileTheStageRows)
{
  for (Constraint c : {Constraint::None, Constraint::Ttc, Constraint::Distance})
    for (Visibility v : {Visibility::Off, Visibility::Actual, Visibility::Virtual}) {
      OcpProblem s = baseSettings(3);
      s.constraint = c;
      s.visibility = v;
      int row = 0;
      for (const TermSlot &t : termSlots(s)) {
        EXPECT_EQ(t.row, row);
        EXPECT_GT(t.rows, 0);
        row += t.rows;
      }
      EXPECT_EQ(row, kStageRows);
      EXPECT_EQ(slotOf(s, "ttc").rows > 0, c == Constraint::Ttc);
      EXPECT_EQ(slotOf(s, "distance").rows > 0, c == Constraint::Distance);
      EXPECT_EQ(slotOf(s, "visibility").rows > 0, v == Visibility::Actual);
      EXPECT_EQ(slotOf(s, "virtual_visibility").rows > 0, v == Visibility::Virtual);
      // A switched-off term leaves zero rows.
      std::mt19937 rng(2);
      std::array<double, kStageRows> r;
      evaluateStage(s, 2, randomState(rng), randomInput(rng), r.data(), nullptr);
      const auto slots = termSlots(s);
      for (size_t i = 0; i < slots.size(); ++i)
        if (slots[i].name == nullptr) {
          for (int j = 0; j < slots[i].rows; ++j)
            EXPECT_EQ(r[static_cast<size_t>(slots[i].row + j)], 0.0);
        }
    }
}

// The per-term costs the solver reports are half the squared rows of each term's slot in the Ceres horizon residual
// (HorizonCost, whose rows the finite-difference tests above check), and their sum is the solver's cost.
TEST(NMPCTerms, TermCostsAreHalfTheSquaredRowsOfTheirSlots)
{
  std::mt19937 rng(4);
  const int N = 8;
  OcpProblem s = baseSettings(N);
  s.uMin = Vec4(0, -10, -10, -10);
  s.uMax = Vec4(30, 10, 10, 10);
  OcpSolverOptions o;
  o.maxIterations = 5;
  o.maxTime = 1.0;
  OcpSolver solver;
  solver.setup(s, o);
  const State x0 = randomState(rng);
  std::vector<double> U;
  for (int k = 0; k < N; ++k) {
    const Vec4 u = randomInput(rng);
    U.insert(U.end(), u.data(), u.data() + 4);
  }
  std::array<double, kTermSlots> c;
  solver.termCosts(x0, U, c.data());
  HorizonCost rows(&solver.problem(), &x0);
  std::vector<std::vector<double>> par{U};
  std::vector<double> r;
  ASSERT_TRUE(nmpcEvaluate(rows, par, r));
  ASSERT_EQ(r.size(), static_cast<size_t>(kStageRows * N));
  const std::array<TermSlot, kTermSlots> slots = termSlots(solver.problem());
  double total = 0;
  int active = 0;
  for (size_t t = 0; t < slots.size(); ++t) {
    double half = 0;
    for (int k = 0; k < N; ++k)
      for (int i = 0; i < slots[t].rows; ++i) {
        const double v = r[static_cast<size_t>(kStageRows * k + slots[t].row + i)];
        half += 0.5 * v * v;
      }
    EXPECT_NEAR(c[t], half, 1e-12 * (1 + half)) << "slot " << t;
    active += half > 0;
    total += half;
  }
  EXPECT_GE(active, 3) << "random controls must load several terms";
  EXPECT_NEAR(solver.cost(x0, U), total, 1e-12 * total);
}

// vpServoNMPCSummary after a solve: every active term by name, costs summing to the solver's final cost, with both
// solvers.
TEST(NMPCTerms, SummaryReportsEachTermCost)
{
  for (auto solver : {vpServoNMPCConfig::SOLVER_STRUCTURED, vpServoNMPCConfig::SOLVER_CERES})
    for (auto constraint : {vpServoNMPCConfig::CONSTRAINT_TTC, vpServoNMPCConfig::CONSTRAINT_NONE}) {
      vpServoNMPCConfig cfg;
      cfg.solver = solver;
      cfg.constraint = constraint;
      vpServoNMPC task(cfg);
      vpColVector n_C(3), v_W(3, 0.0);
      n_C[0] = 0.15; // target right of and below the image centre, 4 m away, closing at 2 m/s
      n_C[1] = 0.1;
      n_C[2] = 1;
      n_C.normalize();
      v_W[0] = 2;
      task.computeControlLawFromBearing(n_C, 4.0, v_W, vpQuaternionVector(0, 0, 0, 1));
      const vpServoNMPCSummary &sum = task.getLastSolveSummary();
      ASSERT_TRUE(sum.status == vpServoNMPCSummary::STATUS_CONVERGED ||
                  sum.status == vpServoNMPCSummary::STATUS_ITERATION_LIMIT);
      std::vector<std::string> expected = {"position", "velocity",        "tilt",       "perception", "visibility",
                                           "ttc",      "safety_distance", "tilt_limit", "thrust",     "rates"};
      if (constraint == vpServoNMPCConfig::CONSTRAINT_NONE)
        expected.erase(expected.begin() + 5);
      EXPECT_EQ(sum.termNames(), expected);
      double total = 0;
      for (const std::string &name : sum.termNames())
        total += sum.termCost(name);
      EXPECT_GT(sum.termCost("position"), 0);
      EXPECT_THROW(sum.termCost("no_such_term"), vpException);
      if (constraint == vpServoNMPCConfig::CONSTRAINT_NONE) {
        EXPECT_THROW(sum.termCost("ttc"), vpException);
      }
      {
        EXPECT_NEAR(total, sum.finalCost, 1e-9 * sum.finalCost);
        if (constraint == vpServoNMPCConfig::CONSTRAINT_TTC && solver == vpServoNMPCConfig::SOLVER_STRUCTURED) {
          std::cout << "per-term cost of one solve (default configuration, " << sum.iterations
                    << " iterations, final cost " << sum.finalCost << "):" << std::endl;
          for (unsigned int i = 0; i < sum.nbTerms; ++i)
            std::cout << "  " << sum.terms[i].name << " " << sum.terms[i].cost << std::endl;
        }
      }
      // A step without a solve reports no term.
      task.reset();
      task.computeControlLawWithoutMeasurement(v_W, vpQuaternionVector(0, 0, 0, 1));
      EXPECT_EQ(task.getLastSolveSummary().nbTerms, 0u);
    }
}
