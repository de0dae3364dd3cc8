/*
 * Outcome of one vpServoNMPC control step. GPL-2.0-or-later.
 */
#ifndef VP_SERVO_NMPC_SUMMARY_H
#define VP_SERVO_NMPC_SUMMARY_H

#include <visp3/core/vpException.h>
#include <visp3/vispnmpc_config.h>

#include <string>
#include <vector>

/*!
  \class vpServoNMPCSummary
  \ingroup group_nmpc
  \brief What happened in the last vpServoNMPC::computeControlLaw() call: status, the solver's summary (iterations,
  cost, termination, times, whether ceres::Solve() stood in for the stage-wise solver) and the cost of each term of
  the optimal control problem.

  \code
  vpColVector u = task.computeControlLaw(s, v_W, q_WB);
  const vpServoNMPCSummary &sum = task.getLastSolveSummary();
  if (sum.status == vpServoNMPCSummary::STATUS_FALLBACK) std::cerr << sum.message << std::endl;
  \endcode

  <b>Cost of each term.</b> After every step that solved (every status but STATUS_NONE, STATUS_OUTAGE_REPLAY and
  STATUS_HOVER) the summary lists the terms the problem is built from, in residual-row order, each with its cost
  \f$\tfrac12\sum_{k=1}^{N} \|w\,\psi(e(x_k, u_{k-1}))\|^2\f$ in the plan this step chose (the solution, or the
  shifted previous plan on STATUS_FALLBACK, clamped to the limits; before the tilt guard, which replaces the command
  but keeps the reason), evaluated on the rollout of its controls from the measured state. The names are
  "position", "velocity", "tilt", "perception", "visibility" (or "virtual_visibility"), "ttc" (or "distance"),
  "tilt_limit", "thrust" and "rates"; a term the configuration switches off (VISIBILITY_OFF, CONSTRAINT_NONE) is
  not listed. The costs sum to finalCost (up to rounding). See doc/design.md, section 4, for each term.

  \code
  task.computeControlLaw(s, v_W, q_WB);
  const vpServoNMPCSummary &sum = task.getLastSolveSummary();
  for (const std::string &name : sum.termNames())
    std::cout << name << ": " << sum.termCost(name) << std::endl; // e.g. "ttc: 12.5" while braking
  double vis = sum.termCost("visibility");                        // throws if the term is not in this problem
  \endcode
*/
class VISPNMPC_EXPORT vpServoNMPCSummary
{
public:
  //! Outcome of a control step.
  enum vpStatus
  {
    STATUS_NONE,              //!< nothing computed yet
    STATUS_CONVERGED,         //!< the solver converged (function/gradient/parameter tolerance)
    STATUS_ITERATION_LIMIT,   //!< iteration or time cap reached; the best iterate is used
    STATUS_FALLBACK,          //!< the solver failed or gave a non-finite result: the shifted previous plan is used
    STATUS_OUTAGE_REPLAY,     //!< no measurement: the next stored control was replayed (no solve)
    STATUS_OUTAGE_PROPAGATED, //!< no measurement: solved from the feature propagated by the model
    STATUS_HOVER,             //!< no measurement for longer than the timeout: safe hover command
    STATUS_TILT_GUARD         //!< measured or predicted tilt beyond vpServoNMPCConfig::tiltSafety: levelling command
  };

  vpStatus status = STATUS_NONE; //!< outcome
  int iterations = 0;            //!< Levenberg-Marquardt iterations (0 when no solve happened)
  double initialCost = 0;        //!< cost of the warm start, \f$\frac12\|r\|^2\f$
  double finalCost = 0;          //!< cost of the returned plan
  double solveTime = 0;          //!< wall time of the whole computeControlLaw(), s
  double ceresTime = 0;          //!< solver total time (stage-wise or ceres::Solve()), s
  double preprocessorTime = 0;   //!< ceres::Solve() preprocessor time, s (0 for the stage-wise solver)
  double jacobianTime = 0;       //!< time in Jacobian evaluations, s
  double residualTime = 0;       //!< time in residual-only evaluations, s
  double linearSolverTime = 0;   //!< time in the linear solver, s
  /*!
    True when the stage-wise solver (vpServoNMPCConfig::SOLVER_STRUCTURED) failed on this solve (a non-finite value,
    a stage block not positive definite) and ceres::Solve() minimised the same problem from the same warm start:
    the plan is its result (\e message says why the stage-wise step failed). Counted by the programs' metrics as
    \c solver_fallbacks.
  */
  bool ceresFallback = false;
  std::string termination;   //!< solver termination type ("CONVERGENCE", "NO_CONVERGENCE", "FAILURE")
  std::string message;       //!< solver message, or the reason of a fallback
  double outageDuration = 0; //!< time since the last measurement, s

  //! Largest number of terms a problem has.
  static constexpr unsigned int MAX_TERMS = 12;
  //! One term of the optimal control problem and its cost.
  struct vpTermCost
  {
    const char *name = ""; //!< term name (a static string of the library)
    double cost = 0;       //!< its cost in the plan of this step
  };
  unsigned int nbTerms = 0;    //!< number of valid entries of terms (0 when this step did not solve)
  vpTermCost terms[MAX_TERMS]; //!< the terms in residual-row order, entries 0 .. nbTerms-1

  //! Names of the terms of this step's problem, in residual-row order (empty when this step did not solve).
  std::vector<std::string> termNames() const
  {
    std::vector<std::string> names;
    for (unsigned int i = 0; i < nbTerms; ++i)
      names.emplace_back(terms[i].name);
    return names;
  }

  /*!
    Cost of the term \e name in the plan of this step.
    \exception vpException::badValue : \e name is not a term of this step's problem (see termNames()).
  */
  double termCost(const std::string &name) const
  {
    for (unsigned int i = 0; i < nbTerms; ++i)
      if (name == terms[i].name)
        return terms[i].cost;
    throw vpException(vpException::badValue, "vpServoNMPCSummary::termCost(): no term \"%s\" in this step's problem",
                      name.c_str());
  }
};

#endif
