/*
 * vpNMPCSolver: the optimal control problem of the model predictive spherical IBVS, as a pure solver object.
 * GPL-2.0-or-later.
 */
#ifndef VP_NMPC_SOLVER_H
#define VP_NMPC_SOLVER_H

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/nmpc/vpNMPCPlan.h>
#include <visp3/nmpc/vpServoNMPCConfig.h>
#include <visp3/nmpc/vpServoNMPCSummary.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/vispnmpc_config.h>

#include <memory>

/*!
  \class vpNMPCSolver
  \ingroup group_nmpc
  \brief The optimal control problem (OCP) of the model predictive spherical IBVS, solved with Ceres: a state, a
  reference and a target prediction in, a vpNMPCPlan out. No flight policy (what to do on a detection outage, on a
  failed solve, on excessive tilt): that is vpServoNMPC, which wraps this object.

  <b>Model</b> (\ref design "doc/design.md"). State \f$ x = [v_W, R_{WB}, \rho_W] \f$ with the attitude-compensated
  relative position \f$ \rho_W = R_{WB}(R_{BC}\, n\, r + p_{BC}) \f$ (bearing \f$ n \f$ and range \f$ r \f$ of the
  target in the camera), input \f$ u = [c, \omega_B] \f$:
  \f[ \dot v_W = R_{WB}(0,0,c)^T + g_W - R_{WB} D R_{WB}^T v_W, \quad \dot R_{WB} = R_{WB}[\omega_B]_\times, \quad
      \dot\rho_W = v_T - v_W, \f]
  discretised with controls held over each step of \f$ \Delta t \f$ (exact attitude exponential, Simpson's rule on
  the rotating thrust, \f$ \rho \f$ exact for the given target motion).

  <b>Problem</b>: \f$ \min_{u_0..u_{N-1}} \sum_{k=1}^{N} \ell_k(x_k, u_{k-1}) \f$ subject to the model and the hard
  bounds \f$ c \in [c_{min}, c_{max}] \f$, \f$ |\omega_{x,y}| \le \omega_{xy,max} \f$, \f$ |\omega_z| \le
  \omega_{z,max} \f$, with the stage cost and soft constraints of vpServoNMPCConfig (position towards the reference
  \f$ p^*_k \f$, velocity relative to the target, tilt, perception, visibility, TTC or distance, tilt limit, inputs).
  Single shooting (the 4N controls are the variables), Levenberg-Marquardt with an iteration and a time cap: the
  stage-wise implementation by default, ceres::Solve() as the reference (vpServoNMPCConfig::solver) and as the
  fallback of a stage-wise solve that fails (vpServoNMPCSummary::ceresFallback).

  <b>Warm start</b> is the solver's business: each solve() after the first starts from the previous plan shifted by
  one step (\f$ u_k \leftarrow u_{k+1} \f$, the last repeated), clamped to the bounds; the first from hover
  \f$ u = (g, 0, 0, 0) \f$, g = vpStandardGravity.

  <b>Actuation lag</b> (vpServoNMPCConfig::actuationDelay = \f$ \tau \f$): the solve starts from the state
  predicted \f$ \tau \f$ ahead with the command in force (setCommandInForce()), and the target prediction is
  re-timed by \f$ \tau \f$.

  Only vpServoNMPCConfig's problem fields are used (not outageMode, outageTimeout, tiltSafety: the policy's).
  Invalid input throws vpServoException and leaves the solver unchanged. A failed or non-finite solve leaves
  the warm start as the plan, with vpServoNMPCSummary::STATUS_FALLBACK in the returned summary; the plan is always
  finite and within the bounds.

  \code
  vpServoNMPCConfig cfg;
  vpNMPCSolver solver(cfg);
  solver.setDesiredRelativePosition(vpColVector({2.1, 0.0, 0.0}));
  solver.setState(n_C, r, v_W, q_WB);      // bearing (camera), range, velocity (world), attitude
  const vpServoNMPCSummary &sum = solver.solve();
  const vpNMPCPlan &plan = solver.getPlan();
  vpColVector u0 = plan.input(0);          // [c, wx, wy, wz] to apply now
  solver.setCommandInForce(u0);            // what the vehicle flies until the next solve
  \endcode
*/
class VISPNMPC_EXPORT vpNMPCSolver
{
public:
  //! Solver with the default vpServoNMPCConfig.
  vpNMPCSolver();
  //! Solver with \e cfg; throws vpServoException if \e cfg is invalid.
  explicit vpNMPCSolver(const vpServoNMPCConfig &cfg);
  ~vpNMPCSolver();
  //! Move (the solver owns its Ceres problem; copying is disabled).
  vpNMPCSolver(vpNMPCSolver &&) noexcept;
  //! Move assignment.
  vpNMPCSolver &operator=(vpNMPCSolver &&) noexcept;
  vpNMPCSolver(const vpNMPCSolver &) = delete;
  vpNMPCSolver &operator=(const vpNMPCSolver &) = delete;

  //! Replace the configuration (validated first). A new horizon length drops the plan.
  void setConfig(const vpServoNMPCConfig &cfg);
  //! Current configuration.
  const vpServoNMPCConfig &getConfig() const;

  //! Constant reference \f$ p^* \f$ (3, world-aligned, m, from the body origin); drops a reference horizon.
  void setDesiredRelativePosition(const vpColVector &p_star);
  //! Per-stage reference: N x 3, row k is \f$ p^* \f$ at stage k+1; kept until replaced or a constant is set.
  void setDesiredRelativePositionHorizon(const vpMatrix &P_star);
  //! Constant target velocity \f$ v_T \f$ (3, world, m/s) over the horizon; drops a per-stage prediction.
  void setTargetVelocity(const vpColVector &v_T_W);
  //! Per-stage target prediction, (N+1) x 6, row k = \f$ [d_k, v_{T,k}] \f$ (see vpServoNMPC::setTargetPrediction()).
  void setTargetPrediction(const vpMatrix &D_T);
  //! Static target, \f$ v_T = 0 \f$.
  void resetTargetVelocity();
  //! Target displacement over the first step of the current target motion (3, world, m).
  vpColVector getTargetDisplacement() const;

  /*!
    The measured state: bearing \e n_C (3, camera frame, normalised here), range \e r (m, in [1e-6, 1e6]), vehicle
    velocity \e v_W (3, world, |v| <= 1e3 m/s) and attitude \e q_WB (unit). The SO(3) representation of the feature
    is continued from the previous one by the minimal rotation onto \e n_C.
  */
  void setState(const vpColVector &n_C, double r, const vpColVector &v_W, const vpQuaternionVector &q_WB);
  //! As above from a feature \e s (its SO(3) representation is taken as it is) with the range \e r.
  void setState(const vpFeatureSphereSO3 &s, double r, const vpColVector &v_W, const vpQuaternionVector &q_WB);
  /*!
    The state from a relative position \e p_W (3, world-aligned, m, target minus body origin) instead of a
    measurement, e.g. propagated by a caller during a detection outage; bearing and range follow from the attitude.
    Returns false, the state unchanged, when \e p_W is not finite or gives a range below 1e-6 m.
  */
  bool setStateFromRelativePosition(const vpColVector &p_W, const vpColVector &v_W, const vpQuaternionVector &q_WB);
  //! Relative position \f$ \rho_W \f$ of the current state (3).
  vpColVector getRelativePosition() const;
  //! Velocity of the current state (3).
  vpColVector getVelocity() const;
  //! True once a state was set.
  bool hasState() const;

  /*!
    A constant external acceleration \f$ a_d \f$ (3, world axes, m/s^2, norm at most vpStandardGravity) acting on the
    vehicle over the whole horizon, added to the model: \f$ \dot v_W = R_{WB}(0,0,c)^T + g_W + a_d - R_{WB} D R_{WB}^T
    v_W \f$. It stands for what the nominal model misses (a thrust constant or mass off by some percent, a drag
    mismatch, wind), estimated by the caller (vpServoNMPC does, see vpServoNMPCConfig::disturbanceTimeConstant):
    with it the plan is offset-free. Default zero; kept until replaced (reset() zeroes it).
  */
  void setDisturbanceAcceleration(const vpColVector &a_W);
  //! The disturbance acceleration in the model (3, world axes, m/s^2).
  vpColVector getDisturbanceAcceleration() const;

  //! The command \e u (4) the vehicle flies from now until the next command: the start of the actuation lag.
  void setCommandInForce(const vpColVector &u);

  /*!
    Solve from the current state: warm start (shifted previous plan, or hover), Levenberg-Marquardt, plan updated.
    Returns the summary of this solve (status STATUS_CONVERGED, STATUS_ITERATION_LIMIT, or STATUS_FALLBACK when
    Ceres failed and the warm start was kept). Throws vpServoException if no state was set.
  */
  const vpServoNMPCSummary &solve();
  //! Advance the plan by one step without solving (shift, re-roll from the current state).
  void advancePlan();
  //! Replace the plan by hover controls (re-rolled from the current state); the next solve warm-starts from it.
  void resetPlanToHover();
  //! Forget the plan, the state and the command in force.
  void reset();
  //! True once a plan was computed (since construction, reset() or a horizon change).
  bool hasPlan() const;

  //! The current plan (empty before the first solve).
  const vpNMPCPlan &getPlan() const;
  //! The current controls, N x 4 (hover before the first solve).
  vpMatrix getControls() const;
  //! Summary of the last solve().
  const vpServoNMPCSummary &getLastSolveSummary() const;

  /*!
    Process-wide tuning for a program that runs this solver in its control loop, called explicitly by that program
    (the library never calls it): glibc's allocator keeps freed memory in the process instead of returning it to the
    OS (mallopt M_MMAP_THRESHOLD 64 MB, M_TRIM_THRESHOLD 256 MB, M_TOP_PAD 16 MB), so the buffers each Ceres Solve()
    allocates do not page-fault every control step (measured: 25 ms -> 4.6 ms of linear-solver time on a cold
    N = 20 solve), and Eigen's own OpenMP parallelism is switched off (Eigen::setNbThreads(1)). Affects the whole
    process; not to be called from worker threads while others allocate. No effect on results.
  */
  static void tuneProcessForRealTime();

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

#endif
