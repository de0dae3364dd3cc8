#include "vpNMPCOcp.h"
#include "vpNMPCCeresOptions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace vpNMPCInternal {
HorizonCost::HorizonCost(const OcpProblem *s, const State *x0) : m_s(s), m_x0(x0)
{
  set_num_residuals(kStageRows * s->N);
  mutable_parameter_block_sizes()->push_back(4 * s->N);
  m_S.setZero(9, 4 * s->N);
  m_Stmp.setZero(9, 4 * s->N);
}

bool HorizonCost::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
  const OcpProblem &s = *m_s;
  const int N = s.N, nU = 4 * N;
  const double *U = parameters[0];
  const bool jac = jacobians != nullptr && jacobians[0] != nullptr;
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMat> J(jac ? jacobians[0] : nullptr, jac ? kStageRows * N : 0, jac ? nU : 0);

  StepJacobian SJ;
  StageJacobian G;
  rolloutStages(
      s, *m_x0, U,
      [&](int k) {
        return StageOutput{residuals + kStageRows * k, jac ? &G : nullptr, jac ? &SJ : nullptr};
      },
      [&](int k, const State &, const StageOutput &) {
        if (!jac)
          return;
        // Block-lower-triangular sensitivities: S_{k+1} = A_k S_k (columns of u_0..u_{k-1}) and B_k for u_k.
        if (k > 0) {
          m_Stmp.leftCols(4 * k).noalias() = SJ.A * m_S.leftCols(4 * k);
          m_S.leftCols(4 * k) = m_Stmp.leftCols(4 * k);
        }
        m_S.middleCols<4>(4 * k) = SJ.B;
        const int row = kStageRows * k, nc = 4 * (k + 1);
        J.block(row, 0, kStateRows, nc).noalias() = G.G * m_S.leftCols(nc);
        J.block(row, 4 * k, kStateRows, 4) += G.H;
        J.block(row + kStateRows, 0, kInputRows, nc).setZero();
        J.block<kInputRows, 4>(row + kStateRows, 4 * k) = G.Hu;
        if (nc < nU)
          J.block(row, nc, kStageRows, nU - nc).setZero();
      });
  for (int i = 0; i < kStageRows * N; ++i)
    if (!std::isfinite(residuals[i]))
      return false;
  return true;
}

void OcpSolver::build()
{
  const int N = m_s.N;
  m_problem.reset();
  m_cost.reset();
  m_U.assign(static_cast<size_t>(4 * N), 0.0);
  for (int k = 0; k < N; ++k)
    m_U[static_cast<size_t>(4 * k)] = m_s.cHover;
  m_warm = m_U;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP; // owned here, reused across solves
  po.enable_fast_removal = false;
  m_problem = std::make_unique<ceres::Problem>(po);
  m_lm.resize(N);
  m_cost = std::make_unique<HorizonCost>(&m_s, &m_x0);
  m_problem->AddResidualBlock(m_cost.get(), nullptr, m_U.data());
  m_builtN = N;
}

void OcpSolver::setup(const OcpProblem &s, const OcpSolverOptions &so)
{
  m_s = s;
  m_solverOptions = so;
  if (m_builtN != s.N)
    build();
  for (int k = 0; k < s.N; ++k)
    for (int i = 0; i < 4; ++i) {
      m_problem->SetParameterLowerBound(m_U.data(), 4 * k + i, s.uMin[i]);
      m_problem->SetParameterUpperBound(m_U.data(), 4 * k + i, s.uMax[i]);
    }
  ceres::Solver::Options &o = m_options;
  setHorizonSolverOptions(o, so.maxIterations, so.maxTime);
  o.gradient_tolerance = 1e-8;
  o.parameter_tolerance = 1e-6;
  // The same iteration for the stage-wise solve.
  setStagewiseLMOptions(o, m_lmOptions);
}

SolveReport OcpSolver::solve(const State &x0)
{
  m_x0 = x0;
  if (!m_solverOptions.structuredSolve)
    return solveWithCeres();
  std::copy(m_U.begin(), m_U.end(), m_warm.begin());
  vpNMPCLevenbergMarquardt::StagewiseLMSummary ls;
  if (m_solverOptions.forceStagewiseFailure)
    ls.message = "stage block not positive definite (forced)";
  else
    ls = m_lm.solve(m_s, x0, m_U.data(), m_lmOptions);
  if (ls.termination != vpNMPCLevenbergMarquardt::StagewiseLMTermination::Failure) {
    SolveReport rep;
    vpNMPCLevenbergMarquardt::copySummary(ls, rep);
    return rep;
  }
  // The stage-wise step failed: the same problem from the same warm start by ceres::Solve().
  std::copy(m_warm.begin(), m_warm.end(), m_U.begin());
  SolveReport rep = solveWithCeres();
  rep.ceresFallback = true;
  rep.stagewiseMessage = ls.message;
  return rep;
}

SolveReport OcpSolver::solveWithCeres()
{
  ceres::Solver::Summary sum;
  ceres::Solve(m_options, m_problem.get(), &sum);
  SolveReport rep;
  copyCeresSummary(sum, rep);
  rep.iterations = static_cast<int>(sum.iterations.size()) - 1;
  return rep;
}

void OcpSolver::setControls(const Vec4 &u)
{
  for (size_t k = 0; k < m_U.size() / 4; ++k)
    Eigen::Map<Vec4>(m_U.data() + 4 * k) = u;
}

void OcpSolver::setControls(const std::vector<double> &U)
{
  std::copy(U.begin(), U.end(), m_U.begin());
}

void OcpSolver::shiftPlan()
{
  if (m_U.size() > 4)
    std::copy(m_U.begin() + 4, m_U.end(), m_U.begin());
}

void OcpSolver::rollout(const State &x0, const std::vector<double> &U, std::vector<State> &states) const
{
  states.resize(static_cast<size_t>(m_s.N + 1));
  states[0] = x0;
  rolloutStages(
      m_s, x0, U.data(), [](int) { return StageOutput{}; },
      [&](int k, const State &x, const StageOutput &) { states[static_cast<size_t>(k + 1)] = x; });
}

double OcpSolver::cost(const State &x0, const std::vector<double> &U) const
{
  // The residuals of HorizonCost::Evaluate() without its Jacobian buffers (the stage-wise solver's cost, which reads
  // only the problem).
  return m_lm.cost(m_s, x0, U.data());
}

void OcpSolver::termCosts(const State &x0, const std::vector<double> &U, double *cost) const
{
  std::array<double, kStageRows> r;
  std::fill(cost, cost + kTermSlots, 0.0);
  rolloutStages(
      m_s, x0, U.data(), [&](int) { return StageOutput{r.data()}; },
      [&](int, const State &, const StageOutput &) { accumulateTermCosts(r.data(), cost); });
}

} // namespace vpNMPCInternal
