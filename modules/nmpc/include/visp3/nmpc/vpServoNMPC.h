/*
 * vpServoNMPC: model predictive spherical IBVS on SO(3) for a quadrotor with a front-looking camera.
 * GPL-2.0-or-later.
 */
#ifndef VP_SERVO_NMPC_H
#define VP_SERVO_NMPC_H

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/nmpc/vpNMPCPlan.h>
#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/nmpc/vpServoNMPCConfig.h>
#include <visp3/nmpc/vpServoNMPCSummary.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/vispnmpc_config.h>

#include <memory>

/*!
  \class vpServoNMPC
  \ingroup group_nmpc
  \brief Nonlinear model predictive visual servoing task (Qin, Yu, Liu, "model predictive spherical IBVS on SO(3)"),
  solved each control period as one Ceres nonlinear least-squares problem.

  The task is the flight policy around a vpNMPCSolver (the optimal control problem, its warm start and its plan):
  what to command on a detection outage, after a failed solve, beyond the safety tilt, and the safe hover. Its plan
  is getPlan() (a vpNMPCPlan with named accessors).

  <b>Model</b> (\ref design "doc/design.md"). State \f$ x = [v_W, q_{WB}, q, r] \f$, input \f$ u = [c, \omega_B] \f$
  (mass normalised thrust along \f$ +z_B \f$, body rates; body x forward, y left, z up): \f[ \dot v_W = R_{WB}(0,0,c)^T
  + g_W, \quad \dot q_{WB} = \tfrac12 q_{WB} \otimes (0, \omega_B), \f] and the spherical feature \f$ q \in SO(3) \f$
  with bearing \f$ n(q) = C(q) e_z \f$ and range \f$ r \f$ follow \f$ \dot a = N(q)^T(-[n]_\times v_C / r - \omega_C)
  \f$, \f$ \dot r = -n^T v_C \f$ with the camera twist \f$ v_C = R_{BC}^T(R_{WB}^T (v_W - v_T) + \omega_B \times p_{BC})
  \f$, \f$ \omega_C = R_{BC}^T \omega_B \f$
  (\f$ v_T \f$ = target velocity: 0, a constant setTargetVelocity(), or per stage setTargetPrediction()). Internally the
  feature is integrated through \f$ \rho_W = R_{WB}(R_{BC} n r + p_{BC}) \f$, for which these kinematics reduce exactly
  to \f$ \dot\rho_W = v_T - v_W \f$; the attitude uses the exact exponential \f$ R_{k+1} = R_k \mathrm{Exp}(\omega\Delta
  t) \f$ and the velocity Simpson's rule on the rotating thrust direction, with controls held over each step.

  <b>Optimal control problem</b> (\ref design "doc/design.md", term by term): single shooting over N steps of \f$\Delta
  t\f$; the 4N controls are the variables with hard bounds \f$ c \in [c_{min}, c_{max}] \f$, \f$|\omega_{x,y}| \le
  \omega_{xy,max}\f$, \f$|\omega_z| \le \omega_{z,max}\f$; the objective and soft constraints are documented in
  vpServoNMPCConfig. Levenberg-Marquardt on one cost block for the whole horizon with analytic stage Jacobians: by
  default Ceres' iteration with a stage-wise (Riccati) linear solve, O(N) per iteration and allocation free, handed
  to ceres::Solve() when its step fails (vpServoNMPCConfig::solver; SOLVER_CERES: ceres::Solve() with
  DENSE_NORMAL_CHOLESKY throughout); warm-started by shifting the previous plan, with an iteration and a time cap.

  <b>Outage</b>: computeControlLawWithoutMeasurement(v_W, q_WB) (no new measurement) either replays the stored plan in
  order (OUTAGE_REPLAY) or propagates the relative position with the measured velocity, \f$ \rho \leftarrow \rho + d_1 -
  \tfrac{\Delta t}{2} (v_{prev} + v_W) \f$ (\f$ d_1 \f$ the target displacement over the first step of the target motion
  in force at the previous call, \f$ \Delta t\, v_T \f$ for a constant velocity), re-derives the feature with the
  measured attitude and keeps solving (OUTAGE_PROPAGATE). After vpServoNMPCConfig::outageTimeout seconds without
  measurement (and before the first one) it commands a safe hover that brakes to rest and levels the vehicle: desired
  acceleration \f$ a = -v_W / (1\,s) \f$ (horizontal and vertical parts each capped at 3 m/s^2), roll/pitch rates \f$
  \omega_{xy} = 2\,\alpha\, (e_z \times f_B)_{xy} / |e_z \times f_B| \f$ turning the body z axis by the angle \f$ \alpha
  \f$ towards the specific force \f$ f = a - g_W \f$ (\f$ f_B \f$ in body axes), thrust \f$ c = (g + a_z) /
  \max(\cos\theta_{tilt}, 0.5) \f$ (clamped to the limits), \f$ \omega_z = 0 \f$. At rest it is the levelling hover \f$
  c = g / \max(\cos\theta_{tilt}, 0.5) \f$ (g = |g_W| = vpStandardGravity).

  <b>Offset-free tracking</b> (vpServoNMPCConfig::disturbanceTimeConstant > 0): every control-law call compares the
  measured velocity change since the previous call with the model's prediction from the command then issued, low-passes
  the difference into an estimate \f$ \hat a_d \f$ of the vehicle's unmodelled acceleration (a mass or thrust
  constant off the nominal, a drag mismatch, wind) and adds it to the model of the next solve
  (vpNMPCSolver::setDisturbanceAcceleration()) and to the safe hover (\f$ f = a - g_W - \hat a_d \f$): no steady
  offset, less lag behind a moving target. It assumes one call per control period.

  <b>Errors</b>: invalid configuration or input (non-finite values, a range outside [1e-6, 1e6] m, a velocity above
  1e3 m/s, zero bearing, a quaternion whose norm differs from 1 by more than 1e-3, N = 0, dt <= 0, negative weights,
  c_min > c_max, an unknown enumerator, ...) throws vpServoException and
  leaves the task unchanged. A failed or non-finite solve falls back to the shifted previous plan
  (vpServoNMPCSummary::STATUS_FALLBACK); the returned command is always finite and within the limits.

  Usage (one control period):
  \code
  vpServoNMPCConfig cfg;                      // 20 x 0.05 s, TTC and actual-image visibility on
  vpServoNMPC task(cfg);
  task.setDesiredRelativePosition(vpColVector({2.0, 0.0, 0.0}));
  vpFeatureSphereSO3 s;
  s.buildFrom(ip, cam, range);                // detection + range estimate
  vpColVector u = task.computeControlLaw(s, v_W, q_WB); // u = [c, wx, wy, wz]
  vpFeatureSphereSO3 s5 = task.getPlan().feature(5); // the predicted feature 5 steps ahead
  // a frame without detection:
  u = task.computeControlLawWithoutMeasurement(v_W, q_WB);
  \endcode

  No process-wide side effect: a program that wants glibc's allocator tuned for the solver calls
  vpNMPCSolver::tuneProcessForRealTime() itself.
*/
class VISPNMPC_EXPORT vpServoNMPC
{
public:
  //! Task with the default vpServoNMPCConfig.
  vpServoNMPC();
  //! Task with \e cfg; throws vpServoException if \e cfg is invalid.
  explicit vpServoNMPC(const vpServoNMPCConfig &cfg);
  ~vpServoNMPC();
  //! Move (the task owns its Ceres problem; copying is disabled).
  vpServoNMPC(vpServoNMPC &&) noexcept;
  //! Move assignment.
  vpServoNMPC &operator=(vpServoNMPC &&) noexcept;
  vpServoNMPC(const vpServoNMPC &) = delete;
  vpServoNMPC &operator=(const vpServoNMPC &) = delete;

  //! Replace the whole configuration (validated first). A new horizon length resets the plan.
  void setConfig(const vpServoNMPCConfig &cfg);
  //! Current configuration.
  const vpServoNMPCConfig &getConfig() const;

  //! Camera origin \e p_BC (3, m) and axes \e R_BC in the body frame.
  void setCameraExtrinsics(const vpColVector &p_BC, const vpRotationMatrix &R_BC);
  //! Intrinsics used to convert the pixel image bound into normalised coordinates.
  void setCameraParameters(const vpCameraParameters &cam);
  //! Image bound of the visibility constraint, pixels (must be non-empty).
  void setImageBound(double uMin, double uMax, double vMin, double vMax);
  //! Horizon length N (> 0) and step dt (> 0, s). A new N resets the plan.
  void setHorizon(unsigned int N, double dt);
  //! Actuation limits: \f$ c \in [c_{min}, c_{max}] \f$ (m/s^2), \f$|\omega_{x,y}| \le \f$ rateXYMax,
  //! \f$|\omega_z| \le \f$ rateZMax (rad/s).
  void setLimits(double thrustMin, double thrustMax, double rateXYMax, double rateZMax);
  //! Objective weights (all >= 0): position Qp (3), velocity Qv (3), tilt, perception, thrust, rates (3).
  void setWeights(const vpColVector &Qp, const vpColVector &Qv, double tilt, double perception, double thrust,
                  const vpColVector &rates);
  //! Soft-constraint penalty weights (>= 0).
  void setPenaltyWeights(double visibility, double ttc, double distance);
  //! Range constraint type with its parameter: \e value is t_c,min (s) for TTC, r_min (m) for distance.
  void setConstraint(vpServoNMPCConfig::vpConstraintType type, double value);
  //! Visibility constraint variant.
  void setVisibility(vpServoNMPCConfig::vpVisibilityType type);
  //! Constant desired relative position \f$ p^* \f$ (3, world-aligned axes, m); clears a reference horizon.
  void setDesiredRelativePosition(const vpColVector &p_star);
  //! Time-varying reference: N x 3 matrix, row k is \f$ p^* \f$ at stage k+1. Kept until replaced or a constant is
  //! set; the caller shifts it each control period.
  void setDesiredRelativePositionHorizon(const vpMatrix &P_star);
  //! Target velocity estimate \f$ v_T \f$ (3, world, m/s), constant over the horizon: prediction and velocity
  //! objective become relative. Replaces a per-stage prediction.
  void setTargetVelocity(const vpColVector &v_T_W);
  /*!
    Per-stage prediction of the target's own motion over the horizon, e.g. vpTargetMotionEstimator's
    predictTargetMotion(N, dt): an (N+1) x 6 matrix whose row k = 0..N is \f$ [d_k, v_{T,k}] \f$, with \f$ d_k \f$
    the target displacement from now at \f$ t = k\,\Delta t \f$ (world, m) and \f$ v_{T,k} \f$ its velocity
    (world, m/s). The model then integrates \f$ \rho_{k+1} = \rho_k + (d_{k+1} - d_k) - \int v_W \f$ (exact for any
    target motion), and the velocity objective and the TTC constraint of stage k use \f$ v_{T,k} \f$. Kept until
    replaced (the caller re-predicts each control period: it is not shifted), by setTargetVelocity() or
    resetTargetVelocity(); a new horizon length drops it (back to \f$ v_{T,0} \f$ held constant). Throws
    vpServoException (task unchanged) on a wrong size, non-finite values, \f$|d_k| > 10^6\f$ m or
    \f$|v_{T,k}| > 10^3\f$ m/s.
  */
  void setTargetPrediction(const vpMatrix &D_T);
  //! Back to the static-target assumption \f$ v_T = 0 \f$ (drops a per-stage prediction too).
  void resetTargetVelocity();

  /*!
    Solve one control step from a new measurement: feature \e s (bearing and its range s.getRange()), body velocity
    \e v_W (3, world) and attitude \e q_WB. Returns \f$ u_0 = [c, \omega_x, \omega_y, \omega_z] \f$.
  */
  vpColVector computeControlLaw(const vpFeatureSphereSO3 &s, const vpColVector &v_W, const vpQuaternionVector &q_WB);
  //! As above with an explicit range \e r (> 0, m) instead of s.getRange().
  vpColVector computeControlLaw(const vpFeatureSphereSO3 &s, double r, const vpColVector &v_W,
                                const vpQuaternionVector &q_WB);
  //! As above from a bearing vector \e n_C (3, camera frame, normalised here) and range \e r.
  vpColVector computeControlLawFromBearing(const vpColVector &n_C, double r, const vpColVector &v_W,
                                           const vpQuaternionVector &q_WB);
  /*!
    Control step without a new measurement (detection outage), see the class description: replay or
    propagate-and-solve, safe hover after the timeout. Before any measurement it returns the hover command.
    Throws vpServoException (task unchanged) on a non-finite or too large \e v_W or a non-unit \e q_WB.
  */
  vpColVector computeControlLawWithoutMeasurement(const vpColVector &v_W, const vpQuaternionVector &q_WB);
  /*!
    Control step without a new measurement whose bearing \e n_C (3, camera frame) and range \e r (m) the caller
    predicted, e.g. from a vpTargetMotionEstimator (vpServoNMPCTracking does): solved as a measurement, but an outage
    step, counted towards vpServoNMPCConfig::outageTimeout since the last measurement, after which it commands the safe
    hover (status STATUS_HOVER); status STATUS_OUTAGE_PROPAGATED otherwise (or STATUS_FALLBACK, STATUS_TILT_GUARD).
    Before any measurement it returns the hover command. Throws vpServoException (task unchanged) on invalid input.
  */
  vpColVector computeControlLawFromPrediction(const vpColVector &n_C, double r, const vpColVector &v_W,
                                              const vpQuaternionVector &q_WB);
  /*!
    The safe hover command, as after an outage longer than the timeout: brake to rest (a = -v / 1 s, capped at
    3 m/s^2) and level, no yaw rate (status STATUS_HOVER). For a caller whose own policy decides that the target is
    lost. The plan is kept (the next measurement warm-starts from it).
  */
  vpColVector computeSafeHover(const vpColVector &v_W, const vpQuaternionVector &q_WB);

  //! Forget the plan and the outage state (next call starts from hover controls).
  void reset();

  //! The current plan: predicted stages and planned inputs, with named accessors (empty before the first solve).
  const vpNMPCPlan &getPlan() const;
  //! The wrapped solver (read-only).
  const vpNMPCSolver &getSolver() const;
  //! Predicted states of the current plan, (N+1) x 12: [v_W (3), q_WB (x,y,z,w), q (x,y,z,w), r]
  //! (getPlan().getStates(); prefer the named accessors of getPlan()).
  vpMatrix getPredictedStates() const;
  //! Predicted relative positions \f$ p_k \f$, (N+1) x 3 (world-aligned, m).
  vpMatrix getPredictedRelativePositions() const;
  //! Planned inputs, N x 4: [c, wx, wy, wz] per stage.
  vpMatrix getPredictedInputs() const;
  //! Status and Ceres summary of the last call.
  const vpServoNMPCSummary &getLastSolveSummary() const;
  //! Status of the last call.
  vpServoNMPCSummary::vpStatus getLastSolveStatus() const;

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

#endif
