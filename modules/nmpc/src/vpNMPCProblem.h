/*
 * Internal (not installed): the optimal control problem of vpServoNMPC as data, and the roll-out every evaluation of
 * it runs. The horizon is one nonlinear least-squares problem over the controls U = [u_0 .. u_{N-1}] (single
 * shooting): the rows of stage k = 1..N are the terms of vpNMPCTerms.h at the predicted state x_k and the control
 * u_{k-1}, the soft constraints among them as penalties, and the controls lie in a box. OcpProblem says what is
 * minimised (model, weights, references, bounds); how (vpNMPCOcp.h's OcpSolverOptions) is apart.
 */
#ifndef VP_NMPC_PROBLEM_INTERNAL_H
#define VP_NMPC_PROBLEM_INTERNAL_H

#include "vpNMPCModel.h"
#include "vpNMPCTerms.h"

#include <visp3/vispnmpc_config.h>

#include <vector>

class vpServoNMPCConfig;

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
struct OcpProblem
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
  double sSafety = 0, safetyMargin = 0.15; //!< safety-distance penalty: weight (0: off), margin above rMin (m)
  double tiltMax = 0.8727;                 //!< tilt limit of the soft barrier, rad
  double cHover = vpStandardGravity;
  double percDelta = 0.1; //!< smoothing of n_z in the perception term
  double epsVis = 0.02, epsTtc = 0.5,
         epsDist = 0.01;    //!< widths of the smooth penalties (normalised, m/s half-width, m)
  double epsTilt = 0.02;    //!< width of the smooth tilt-limit penalty, rad
  double epsSafety = 0.05;  //!< width of the safety-distance penalty's C1 hinge, m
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
  //! The box of every control u_k = [c, w].
  Vec4 uMin = Vec4::Constant(-1e300), uMax = Vec4::Constant(1e300);
  //! Target velocity at stage k (0..N).
  Vec3 targetVelocity(int k) const { return targetVel.empty() ? model.vT : targetVel[static_cast<size_t>(k)]; }
  //! Target displacement over step k -> k+1 (0..N-1).
  Vec3 targetStepAt(int k) const
  {
    return targetStep.empty() ? Vec3(model.dt * model.vT) : targetStep[static_cast<size_t>(k)];
  }
};

//! The problem of a validated configuration c (the target prediction, reference horizon, disturbance and the
//! references that follow the target's acceleration are the caller's).
OcpProblem problemFromConfig(const vpServoNMPCConfig &c);
//! A constant external acceleration a (world axes) of the vehicle: it enters the model exactly as a change of gravity
//! (both are world-frame accelerations added to the thrust and the drag), and the hover thrust follows.
void setDisturbance(OcpProblem &s, const Vec3 &a);
//! Tilt and thrust references of each stage from the predicted target velocities s.targetVel (N + 1 entries), their
//! tilt within half s.tiltMax (see vpServoNMPCConfig::followTargetAcceleration); empty (level, hover thrust) unless
//! follow and the prediction spans the horizon.
void updateFeedForward(OcpProblem &s, bool follow);

/*!
  A target prediction (displacements d_k from now and velocities v_k at stage k, k = 0..N) re-timed by the actuation
  lag a = tau / dt: stage k of the plan is at t + tau + k dt (linear interpolation between the given stages, the last
  interval extended beyond stage N). Gives the displacement over each step k -> k+1 (N), the velocities (N + 1) and
  the displacement over the lag.
*/
void retimeTargetPrediction(const std::vector<Vec3> &d, const std::vector<Vec3> &v, double a, std::vector<Vec3> &steps,
                            std::vector<Vec3> &vel, Vec3 &delayStep);

//! The model step k -> k+1 (k = 0..N-1) with the target motion of that step.
inline void stageStep(const OcpProblem &s, int k, const State &x, const Vec4 &u, State &xn, StepJacobian *J = nullptr)
{
  if (s.targetStep.empty())
    step(s.model, x, u, xn, J);
  else
    step(s.model, x, u, s.targetStep[static_cast<size_t>(k)], xn, J);
}

//! Where the roll-out writes step k: the kStageRows rows of stage k + 1 (not evaluated when null), their Jacobian and
//! the step Jacobian (each when not null).
struct StageOutput
{
  double *rows = nullptr;
  StageJacobian *jacobian = nullptr;
  StepJacobian *step = nullptr;
};

/*!
  The roll-out of U (4N values) from x0 over the stage model, the one loop behind every evaluation of the horizon:
  for k = 0..N-1 the step x_k -> x_{k+1} with u_k, the rows of stage k + 1 at (x_{k+1}, u_k) into out(k), then
  visit(k, x_{k+1}, out(k)). Allocation free.
*/
template <class Out, class Visit>
void rolloutStages(const OcpProblem &s, const State &x0, const double *U, Out out, Visit visit)
{
  State x = x0, xn;
  for (int k = 0; k < s.N; ++k) {
    const Eigen::Map<const Vec4> u(U + 4 * k);
    const StageOutput o = out(k);
    stageStep(s, k, x, u, xn, o.step);
    x = xn;
    if (o.rows)
      evaluateStage(s, k + 1, x, u, o.rows, o.jacobian);
    visit(k, x, o);
  }
}

} // namespace vpNMPCInternal
#endif
