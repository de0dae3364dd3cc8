/*
 * Outcome of one vpServoNMPC control step. GPL-2.0-or-later.
 */
#ifndef VP_SERVO_NMPC_SUMMARY_H
#define VP_SERVO_NMPC_SUMMARY_H

#include <string>

/*!
  \class vpServoNMPCSummary
  \ingroup group_nmpc
  \brief What happened in the last vpServoNMPC::computeControlLaw() call: status and a copy of the Ceres solver
  summary (iterations, cost, termination, times).

  \code
  vpColVector u = task.computeControlLaw(s, v_W, q_WB);
  const vpServoNMPCSummary &sum = task.getLastSolveSummary();
  if (sum.status == vpServoNMPCSummary::STATUS_FALLBACK) std::cerr << sum.message << std::endl;
  \endcode
*/
class vpServoNMPCSummary
{
public:
  //! Outcome of a control step.
  enum vpStatus
  {
    STATUS_NONE,              //!< nothing computed yet
    STATUS_CONVERGED,         //!< Ceres converged (function/gradient/parameter tolerance)
    STATUS_ITERATION_LIMIT,   //!< iteration or time cap reached; the best iterate is used
    STATUS_FALLBACK,          //!< the solver failed or gave a non-finite result: the shifted previous plan is used
    STATUS_OUTAGE_REPLAY,     //!< no measurement: the next stored control was replayed (no solve)
    STATUS_OUTAGE_PROPAGATED, //!< no measurement: solved from the feature propagated by the model
    STATUS_HOVER,             //!< no measurement for longer than the timeout: safe hover command
    STATUS_TILT_GUARD         //!< measured or predicted tilt beyond vpServoNMPCConfig::tiltSafety: levelling command
  };

  vpStatus status = STATUS_NONE; //!< outcome
  int iterations = 0;            //!< Ceres iterations (0 when no solve happened)
  double initialCost = 0;        //!< cost of the warm start, \f$\frac12\|r\|^2\f$
  double finalCost = 0;          //!< cost of the returned plan
  double solveTime = 0;          //!< wall time of the whole computeControlLaw(), s
  double ceresTime = 0;          //!< Ceres total time, s
  double preprocessorTime = 0;   //!< Ceres preprocessor time, s
  double jacobianTime = 0;       //!< time in Jacobian evaluations, s
  double residualTime = 0;       //!< time in residual-only evaluations, s
  double linearSolverTime = 0;   //!< time in the linear solver, s
  //! Multiple shooting: largest component of the solved plan's continuity defects
  //! \f$ x_k \boxminus f(x_{k-1}, u_{k-1}) \f$ (m/s, rad, m); 0 in single shooting. The predicted states returned
  //! by vpServoNMPC are always the exact rollout of the planned controls, so this says how far the optimiser's own
  //! state iterate was from it.
  double continuityDefect = 0;
  std::string termination;   //!< Ceres termination type ("CONVERGENCE", "NO_CONVERGENCE", ...)
  std::string message;       //!< Ceres message or the reason of a fallback
  double outageDuration = 0; //!< time since the last measurement, s
};

#endif
