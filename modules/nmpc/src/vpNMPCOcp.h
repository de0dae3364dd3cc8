/*
 * Internal (not installed): the optimal control problem of vpServoNMPC (vpNMPCProblem.h) as one Ceres cost function
 * over the whole horizon (single shooting: the controls are the variables), with analytic stage-wise sensitivities,
 * and the solver that minimises it: the stage-wise Levenberg-Marquardt iteration (vpNMPCHorizonLM.h) by default,
 * ceres::Solve() on the same cost block as the reference and as the fallback of a stage-wise solve that fails. The rows
 * of a stage are the terms of vpNMPCTerms.h.
 */
#ifndef VP_NMPC_OCP_INTERNAL_H
#define VP_NMPC_OCP_INTERNAL_H

#include "vpNMPCHorizonLM.h"
#include "vpNMPCProblem.h"

#include <ceres/ceres.h>

#include <memory>
#include <string>
#include <vector>

namespace vpNMPCInternal {
//! How OcpSolver minimises an OcpProblem.
struct OcpSolverOptions
{
  int maxIterations = 10;
  double maxTime = 0.04; //!< s
  //! Solve with HorizonLM (stage-wise linear algebra, vpNMPCHorizonLM.h) instead of ceres::Solve on the dense
  //! horizon block. Same iteration, same result up to rounding.
  bool structuredSolve = true;
  //! Makes every stage-wise solve fail as a non-positive-definite stage block would (the fallback's test).
  bool forceStagewiseFailure = false;
};

//! The whole horizon as one cost block: parameters U = [u_0 .. u_{N-1}] (4N), residuals kStageRows N.
class HorizonCost final : public ceres::CostFunction
{
public:
  HorizonCost(const OcpProblem *s, const State *x0);
  bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
  const OcpProblem *m_s;
  const State *m_x0;
  mutable Eigen::Matrix<double, 9, Eigen::Dynamic> m_S, m_Stmp; // d x_k / d U, columns of u_0..u_{k-1}
};

struct SolveReport
{
  bool usable = false;
  int iterations = 0;
  double initialCost = 0, finalCost = 0;
  double totalTime = 0, preprocessorTime = 0, jacobianTime = 0, residualTime = 0, linearSolverTime = 0;
  //! The stage-wise solve failed (a non-finite value, a stage block not positive definite) and ceres::Solve() on the
  //! same problem, from the same warm start, gave this result.
  bool ceresFallback = false;
  std::string stagewiseMessage; //!< with ceresFallback: why the stage-wise solve failed
  std::string termination;
  std::string message;
};

class OcpSolver
{
public:
  //! (Re)build when the horizon changes; otherwise only refresh the bounds and options.
  void setup(const OcpProblem &s, const OcpSolverOptions &o);
  //! Solve from x0 starting at the current U (warm start done by the caller). Returns the report.
  SolveReport solve(const State &x0);
  std::vector<double> &controls() { return m_U; }
  const std::vector<double> &controls() const { return m_U; }
  OcpProblem &problem() { return m_s; }
  const OcpProblem &problem() const { return m_s; }
  //! Roll the model out from x0 with U (states 0..N).
  void rollout(const State &x0, const std::vector<double> &U, std::vector<State> &states) const;
  //! Total cost 1/2 |r|^2 of U from x0 (used by tests).
  double cost(const State &x0, const std::vector<double> &U) const;
  //! Cost 1/2 |rows|^2 of each term slot (termSlots() order) summed over the stages of the rollout of U from x0,
  //! into cost[0 .. kTermSlots-1]; their sum is cost(x0, U). Allocation free.
  void termCosts(const State &x0, const std::vector<double> &U, double *cost) const;

  //! Warm start for the next period: drop the applied first control (the last one is repeated).
  void shiftPlan();
  //! Replace the plan (every stage = u, or the given controls).
  void setControls(const Vec4 &u);
  void setControls(const std::vector<double> &U);

private:
  void build();
  SolveReport solveWithCeres();

  OcpProblem m_s;
  State m_x0;
  std::vector<double> m_U, m_warm; // controls; the warm start, kept for the fallback
  std::unique_ptr<HorizonCost> m_cost;
  std::unique_ptr<ceres::Problem> m_problem;
  ceres::Solver::Options m_options;
  HorizonLM m_lm;
  vpNMPCLevenbergMarquardt::StagewiseLMOptions m_lmOptions;
  OcpSolverOptions m_solverOptions;
  int m_builtN = -1;
};

} // namespace vpNMPCInternal
#endif
