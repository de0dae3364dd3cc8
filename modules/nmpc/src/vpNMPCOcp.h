/*
 * Internal (not installed): the optimal control problem of vpServoNMPC as one Ceres cost function over the whole
 * horizon (single shooting: the controls are the variables), with analytic stage-wise sensitivities, and the solver
 * that minimises it: the stage-wise Levenberg-Marquardt iteration (vpNMPCHorizonLM.h) by default, ceres::Solve() on
 * the same cost block as the reference and as the fallback of a stage-wise solve that fails. The rows of a stage are
 * the terms of vpNMPCTerms.h.
 */
#ifndef VP_NMPC_OCP_INTERNAL_H
#define VP_NMPC_OCP_INTERNAL_H

#include "vpNMPCHorizonLM.h"
#include "vpNMPCModel.h"
#include "vpNMPCTerms.h"

#include <ceres/ceres.h>

#include <memory>
#include <string>
#include <vector>

namespace vpNMPCInternal {
enum class Constraint
{
  None,
  Ttc,
  Distance
};
enum class Visibility
{
  Off,
  Actual,
  Virtual
};

//! Everything the cost needs; weights are already square-rooted.
struct OcpSettings
{
  int N = 20;
  ModelParams model;
  Vec3 sPos = Vec3::Ones(), sVel = Vec3::Ones();
  double sTilt = 1, sTiltLimit = 1, sPerc = 1, sVis = 1, sTtc = 1, sDist = 1, sThrust = 1, terminal = 1;
  Vec3 sRate = Vec3::Ones();
  Constraint constraint = Constraint::Ttc;
  Visibility visibility = Visibility::Actual;
  double xMin = -0.74, xMax = 0.74, yMin = -0.45, yMax = 0.45; //!< image bound, normalised coordinates
  double tcMin = 2.0, rMin = 2.0;
  double tiltMax = 0.8727; //!< tilt limit of the soft barrier, rad
  double cHover = 9.81;
  double percDelta = 0.1; //!< smoothing of n_z in the perception term
  double epsVis = 0.02, epsTtc = 0.5,
         epsDist = 0.01;    //!< widths of the smooth penalties (normalised, m/s half-width, m)
  double epsTilt = 0.02;    //!< width of the smooth tilt-limit penalty, rad
  std::vector<Vec3> pRef;   //!< p*_k, k = 1..N (index k-1)
  Vec3 vRef = Vec3::Zero(); //!< velocity relative to the target
  //! Per-stage prediction of the target's own motion (vpServoNMPC::setTargetPrediction): targetStep[k] is its
  //! displacement over step k -> k+1 (N entries), targetVel[k] its velocity at stage k (N + 1 entries). Empty: the
  //! target moves with the constant model.vT.
  std::vector<Vec3> targetStep, targetVel;
  //! Tilt and thrust references that follow the target's predicted acceleration (empty: level, hover thrust): the
  //! tilt term of stage k measures the body z axis in the frame tiltRefT[k-1] (R_ref^T, R_ref taking e_z to the
  //! specific force that matches the target's acceleration), and the thrust row of the input of stage k is taken
  //! about thrustRef[k-1].
  std::vector<Mat3> tiltRefT;
  std::vector<double> thrustRef;
  //! Target velocity at stage k (0..N).
  Vec3 targetVelocity(int k) const { return targetVel.empty() ? model.vT : targetVel[static_cast<size_t>(k)]; }
  //! Target displacement over step k -> k+1 (0..N-1).
  Vec3 targetStepAt(int k) const
  {
    return targetStep.empty() ? Vec3(model.dt * model.vT) : targetStep[static_cast<size_t>(k)];
  }
  //! Solve with HorizonLM (stage-wise linear algebra, vpNMPCHorizonLM.h) instead of ceres::Solve on the dense
  //! horizon block. Same iteration, same result up to rounding.
  bool structuredSolve = true;
};

//! The model step k -> k+1 (k = 0..N-1) with the target motion of that step.
void stageStep(const OcpSettings &s, int k, const State &x, const Vec4 &u, State &xn, StepJacobian *J = nullptr);

//! The whole horizon as one cost block: parameters U = [u_0 .. u_{N-1}] (4N), residuals kStageRows N.
class HorizonCost final : public ceres::CostFunction
{
public:
  HorizonCost(const OcpSettings *s, const State *x0);
  bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
  const OcpSettings *m_s;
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
  void setup(const OcpSettings &s, const Vec4 &uMin, const Vec4 &uMax, int maxIterations, double maxTime);
  //! Solve from x0 starting at the current U (warm start done by the caller). Returns the report.
  SolveReport solve(const State &x0);
  std::vector<double> &controls() { return m_U; }
  const std::vector<double> &controls() const { return m_U; }
  OcpSettings &settings() { return m_s; }
  const OcpSettings &settings() const { return m_s; }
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
  //! Makes every stage-wise solve fail as a non-positive-definite stage block would (the fallback's test).
  void forceStagewiseFailure(bool on) { m_forceStagewiseFailure = on; }

private:
  void build();
  SolveReport solveWithCeres();

  OcpSettings m_s;
  State m_x0;
  std::vector<double> m_U, m_warm; // controls; the warm start, kept for the fallback
  std::unique_ptr<HorizonCost> m_cost;
  std::unique_ptr<ceres::Problem> m_problem;
  ceres::Solver::Options m_options;
  HorizonLM m_lm;
  HorizonLMOptions m_lmOptions;
  Vec4 m_uMin = Vec4::Constant(-1e300), m_uMax = Vec4::Constant(1e300);
  int m_builtN = -1;
  bool m_forceStagewiseFailure = false;
};

} // namespace vpNMPCInternal
#endif
