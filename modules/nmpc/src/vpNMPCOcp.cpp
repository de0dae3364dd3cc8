#include "vpNMPCOcp.h"
#include "vpNMPCCeresOptions.h"
#include "vpNMPCMultipleShooting.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace vpNMPCInternal {
void stageStep(const OcpSettings &s, int k, const State &x, const Vec4 &u, State &xn, StepJacobian *J)
{
  if (s.targetStep.empty())
    step(s.model, x, u, xn, J);
  else
    step(s.model, x, u, s.targetStep[static_cast<size_t>(k)], xn, J);
}

HorizonCost::HorizonCost(const OcpSettings *s, const State *x0) : m_s(s), m_x0(x0)
{
  set_num_residuals(kStageRows * s->N);
  mutable_parameter_block_sizes()->push_back(4 * s->N);
  m_S.setZero(9, 4 * s->N);
  m_Stmp.setZero(9, 4 * s->N);
}

bool HorizonCost::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
  const OcpSettings &s = *m_s;
  const int N = s.N, nU = 4 * N;
  const double *U = parameters[0];
  const bool jac = jacobians != nullptr && jacobians[0] != nullptr;
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMat> J(jac ? jacobians[0] : nullptr, jac ? kStageRows * N : 0, jac ? nU : 0);

  State x = *m_x0, xn;
  StepJacobian SJ;
  StageJacobian G;
  for (int k = 0; k < N; ++k) {
    const Eigen::Map<const Vec4> u(U + 4 * k);
    stageStep(s, k, x, u, xn, jac ? &SJ : nullptr);
    if (jac) {
      // Block-lower-triangular sensitivities: S_{k+1} = A_k S_k (columns of u_0..u_{k-1}) and B_k for u_k.
      if (k > 0) {
        m_Stmp.leftCols(4 * k).noalias() = SJ.A * m_S.leftCols(4 * k);
        m_S.leftCols(4 * k) = m_Stmp.leftCols(4 * k);
      }
      m_S.middleCols<4>(4 * k) = SJ.B;
    }
    x = xn;
    double *res = residuals + kStageRows * k;
    evaluateStage(s, k + 1, x, u, res, jac ? &G : nullptr);
    if (jac) {
      const int row = kStageRows * k, nc = 4 * (k + 1);
      J.block(row, 0, kStateRows, nc).noalias() = G.G * m_S.leftCols(nc);
      J.block(row, 4 * k, kStateRows, 4) += G.H;
      J.block(row + kStateRows, 0, kInputRows, nc).setZero();
      J.block<kInputRows, 4>(row + kStateRows, 4 * k) = G.Hu;
      if (nc < nU)
        J.block(row, nc, kStageRows, nU - nc).setZero();
    }
  }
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
  m_stageCosts.clear();
  m_statesValid = false;
  m_U.assign(static_cast<size_t>(4 * N), 0.0);
  for (int k = 0; k < N; ++k)
    m_U[static_cast<size_t>(4 * k)] = m_s.cHover;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP; // owned here, reused across solves
  po.enable_fast_removal = false;
  m_problem = std::make_unique<ceres::Problem>(po);
  if (!m_s.multipleShooting) {
    m_lm.resize(N);
    m_cost = std::make_unique<HorizonCost>(&m_s, &m_x0);
    m_problem->AddResidualBlock(m_cost.get(), nullptr, m_U.data());
  } else {
    m_xbar.assign(static_cast<size_t>(N + 1), State());
    m_D.assign(static_cast<size_t>(9 * N), 0.0);
    m_targetPosStates.assign(static_cast<size_t>(N + 1), Vec3::Zero());
    m_targetPosNew.assign(static_cast<size_t>(N + 1), Vec3::Zero());
    for (int k = 1; k <= N; ++k) {
      m_stageCosts.push_back(std::make_unique<ShootingStageCost>(&m_s, k, &m_x0, &m_xbar));
      double *u = m_U.data() + 4 * (k - 1), *d = m_D.data() + 9 * (k - 1);
      if (k == 1)
        m_problem->AddResidualBlock(m_stageCosts.back().get(), nullptr, u, d);
      else
        m_problem->AddResidualBlock(m_stageCosts.back().get(), nullptr, d - 9, u, d);
    }
  }
  m_builtN = N;
  m_builtMultiple = m_s.multipleShooting;
}

void OcpSolver::setup(const OcpSettings &s, const Vec4 &uMin, const Vec4 &uMax, int maxIterations, double maxTime)
{
  m_s = s;
  if (m_builtN != s.N || m_builtMultiple != s.multipleShooting)
    build();
  m_uMin = uMin;
  m_uMax = uMax;
  for (int k = 0; k < s.N; ++k) {
    double *u = m_U.data() + (m_s.multipleShooting ? 4 * k : 0);
    const int off = m_s.multipleShooting ? 0 : 4 * k;
    for (int i = 0; i < 4; ++i) {
      m_problem->SetParameterLowerBound(u, off + i, uMin[i]);
      m_problem->SetParameterUpperBound(u, off + i, uMax[i]);
    }
  }
  ceres::Solver::Options &o = m_options;
  setHorizonSolverOptions(o, maxIterations, maxTime);
  if (m_s.multipleShooting) {
    o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    o.sparse_linear_algebra_library_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)
                                               ? ceres::EIGEN_SPARSE
                                               : ceres::SUITE_SPARSE;
  }
  o.gradient_tolerance = 1e-8;
  o.parameter_tolerance = 1e-6;
  if (m_s.multipleShooting) {
    // Plain Levenberg damping (D = I, no column scaling) for multiple shooting. The state columns are dominated by
    // the stiff continuity rows, so Marquardt's diag(J^T J) damping and Jacobi scaling both damp (and squash) the
    // one direction that matters, controls and states moving together along the dynamics; with them the first step
    // from hover was often tiny and Ceres stopped on the function tolerance, never leaving hover (measured in the
    // runner's stationary scenario). With D = I the radius bounds the step in the variables' own units.
    o.jacobi_scaling = false;
    o.min_lm_diagonal = 1.0;
    o.max_lm_diagonal = 1.0;
    // The continuity rows dominate the cost far from a solution, so a relative cost change of 1e-4 is not a sign of
    // convergence there: with it, the first solve from hover could stop after one short step and stay at hover
    // (measured with continuityWeight >= 3e5; at 1e4 it also cost visibility margin in the closed loop).
    o.function_tolerance = 1e-6;
  }
  // The same iteration for the structured single-shooting solve.
  setStagewiseLMOptions(o, m_lmOptions);
}

SolveReport OcpSolver::solve(const State &x0)
{
  m_x0 = x0;
  if (m_s.multipleShooting) {
    if (!m_statesValid) {
      // No previous states: start from the rollout of the warm-start controls (zero defects).
      rollout(x0, m_U, m_xbar);
    } else {
      // The target motion enters the model only through rho_{k+1} = rho_k + dpT_k - dt v_k + ..., so a new prediction
      // moves the states of the same controls by the change of the target's displacement D_k from stage 0: applied,
      // the warm start stays consistent (without it a jumpy estimate left continuity defects of 1-2.6 and the
      // Monte-Carlo flights lost the target).
      targetPositions(m_targetPosNew);
      for (int k = 1; k <= m_s.N; ++k)
        m_xbar[static_cast<size_t>(k)].rho +=
            m_targetPosNew[static_cast<size_t>(k)] - m_targetPosStates[static_cast<size_t>(k)];
    }
    targetPositions(m_targetPosStates);
    m_xbar[0] = x0;
    std::fill(m_D.begin(), m_D.end(), 0.0);
    // Of the two starting points, kept states or the rollout of the same controls, take the cheaper. The kept states
    // are the better start while the plan stays valid; when the measurements jump (noise, latency, a wild target
    // velocity estimate) their continuity defects can make them far worse (measured in the Monte-Carlo campaign:
    // defects of 5 m/s and a warm-start cost 1000x the rollout's, ending in a lost target).
    if (m_statesValid) {
      const double kept = liftedCost();
      const double rolled = cost(x0, m_U);
      if (rolled < kept)
        rollout(x0, m_U, m_xbar);
    }
  }
  if (!m_s.multipleShooting && m_s.structuredSolve) {
    const HorizonLMSummary ls = m_lm.solve(m_s, x0, m_uMin, m_uMax, m_U.data(), m_lmOptions);
    SolveReport rep;
    vpNMPCLineSearch::copySummary(ls, rep);
    return rep;
  }
  ceres::Solver::Summary sum;
  ceres::Solve(m_options, m_problem.get(), &sum);

  SolveReport rep;
  copyCeresSummary(sum, rep);
  rep.iterations = static_cast<int>(sum.iterations.size()) - 1;
  if (m_s.multipleShooting) {
    // Keep the solved states (x = xbar [+] d) as the next warm start.
    for (int k = 1; k <= m_s.N; ++k)
      m_xbar[static_cast<size_t>(k)] = boxplus(m_xbar[static_cast<size_t>(k)],
                                               Eigen::Map<const Eigen::Matrix<double, 9, 1>>(m_D.data() + 9 * (k - 1)));
    std::fill(m_D.begin(), m_D.end(), 0.0);
    rep.maxDefect = maxContinuityDefect();
    m_statesValid = rep.usable;
  }
  return rep;
}

double OcpSolver::liftedCost() const
{
  double c = 0;
  std::array<double, kShootingRows> r;
  for (size_t k = 0; k < m_stageCosts.size(); ++k) {
    const double *u = m_U.data() + 4 * k, *d = m_D.data() + 9 * k;
    const double *pFirst[2] = {u, d}, *pNext[3] = {d - 9, u, d};
    if (!m_stageCosts[k]->Evaluate(k == 0 ? pFirst : pNext, r.data(), nullptr))
      return std::numeric_limits<double>::infinity();
    for (double v : r)
      c += 0.5 * v * v;
  }
  return c;
}

void OcpSolver::setControls(const Vec4 &u)
{
  for (size_t k = 0; k < m_U.size() / 4; ++k)
    Eigen::Map<Vec4>(m_U.data() + 4 * k) = u;
  m_statesValid = false;
}

void OcpSolver::setControls(const std::vector<double> &U)
{
  m_U = U;
  m_statesValid = false;
}

void OcpSolver::shiftPlan()
{
  if (m_U.size() > 4)
    std::copy(m_U.begin() + 4, m_U.end(), m_U.begin());
  if (!m_s.multipleShooting || !m_statesValid)
    return;
  const int N = m_s.N;
  const Vec3 origin = m_targetPosStates[1]; // stage 1 becomes stage 0
  for (int k = 1; k < N; ++k) {
    m_xbar[static_cast<size_t>(k)] = m_xbar[static_cast<size_t>(k + 1)];
    m_targetPosStates[static_cast<size_t>(k)] = m_targetPosStates[static_cast<size_t>(k + 1)] - origin;
  }
  // The new last stage: the model from the (shifted) last state with the repeated last control.
  State last;
  stageStep(m_s, N - 1, m_xbar[static_cast<size_t>(N - 1)], Eigen::Map<const Vec4>(m_U.data() + 4 * (N - 1)), last);
  m_xbar[static_cast<size_t>(N)] = last;
  m_targetPosStates[static_cast<size_t>(N)] = m_targetPosStates[static_cast<size_t>(N - 1)] + m_s.targetStepAt(N - 1);
}

void OcpSolver::targetPositions(std::vector<Vec3> &out) const
{
  out.resize(static_cast<size_t>(m_s.N + 1));
  out[0].setZero();
  for (int k = 0; k < m_s.N; ++k)
    out[static_cast<size_t>(k + 1)] = out[static_cast<size_t>(k)] + m_s.targetStepAt(k);
}

double OcpSolver::maxContinuityDefect() const
{
  double worst = 0;
  State f;
  for (int k = 1; k <= m_s.N; ++k) {
    stageStep(m_s, k - 1, m_xbar[static_cast<size_t>(k - 1)], Eigen::Map<const Vec4>(m_U.data() + 4 * (k - 1)), f);
    worst = std::max(worst, boxminus(m_xbar[static_cast<size_t>(k)], f).lpNorm<Eigen::Infinity>());
  }
  return worst;
}

void OcpSolver::rollout(const State &x0, const std::vector<double> &U, std::vector<State> &states) const
{
  states.resize(static_cast<size_t>(m_s.N + 1));
  states[0] = x0;
  for (int k = 0; k < m_s.N; ++k)
    stageStep(m_s, k, states[static_cast<size_t>(k)], Eigen::Map<const Vec4>(U.data() + 4 * k),
              states[static_cast<size_t>(k + 1)]);
}

double OcpSolver::cost(const State &x0, const std::vector<double> &U) const
{
  // The residuals of HorizonCost::Evaluate() without its Jacobian buffers (the stage-wise solver's single-shooting
  // cost, which reads only the settings): called every multiple-shooting step.
  return m_lm.cost(m_s, x0, U.data());
}

void OcpSolver::termCosts(const State &x0, const std::vector<double> &U, double *cost) const
{
  State x = x0, xn;
  std::array<double, kStageRows> r;
  std::fill(cost, cost + kTermSlots, 0.0);
  for (int k = 0; k < m_s.N; ++k) {
    const Eigen::Map<const Vec4> u(U.data() + 4 * k);
    stageStep(m_s, k, x, u, xn);
    x = xn;
    evaluateStage(m_s, k + 1, x, u, r.data(), nullptr);
    accumulateTermCosts(r.data(), cost);
  }
}

} // namespace vpNMPCInternal
