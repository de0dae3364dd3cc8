/*
 * Configuration of vpServoNMPC (model predictive spherical IBVS on SO(3)).
 * GPL-2.0-or-later.
 */
#ifndef VP_SERVO_NMPC_CONFIG_H
#define VP_SERVO_NMPC_CONFIG_H

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/vispnmpc_config.h>

#include <cmath>

/*!
  \class vpServoNMPCConfig
  \ingroup group_nmpc
  \brief All parameters of vpServoNMPC, with documented defaults (each cost term in \ref design "doc/design.md",
  the tuning in doc/nmpc.md).

  Frames: world W z up, body B x forward / y left / z up, camera C (ViSP: z optical axis, x right, y down).
  Units: metres, seconds, radians, pixels; thrust is mass-normalised (m/s^2).

  The stage cost (k = 1..N, all terms are squared residuals, weights are multiplied in squared, i.e. a weight w
  contributes \f$ w\,e^2 \f$):
  \f[
  \ell_k = \|p^*_k - p_k\|^2_{Q_p} + \|v^*_k - (v_k - v_T)\|^2_{Q_v} + w_t \|(R_{WB,k} e_z)_{xy}\|^2
         + w_s \Big(\frac{n_x}{h(n_z)}\Big)^2 + \|u_{k-1} - u^*\|^2_R + \text{penalties},
  \f]
  with \f$ p_k = R_{WB,k}(R_{BC}\, n(q_k)\, r_k + p_{BC}) \f$ (attitude-compensated relative position),
  \f$ u^* = (g, 0, 0, 0) \f$ (g = vpStandardGravity), \f$ h(z) = \tfrac12 (z + \sqrt{z^2 + 4\delta^2}) \f$, \f$\delta =
  0.1\f$ (a smooth positive version of \f$ n_z \f$ so the perception term stays bounded when the target is beside or
  behind the camera). Soft constraints \f$ g \le 0 \f$ enter as residuals \f$ \sqrt{w}\,\phi(g) \f$ with the smooth
  hinge \f$ \phi(g) = \tfrac12 (g + \sqrt{g^2 + \epsilon^2}) \approx \max(0, g) \f$ (\f$\epsilon\f$ = 0.02 normalised
  image units, 0.01 m for the distance), smooth so that the Gauss-Newton model sees a constraint before it is crossed;
  the TTC row uses instead the compact-support hinge \f$ (g + a)^2 / (4a) \f$ on \f$ [-a, a] \f$ (0 below,
  \f$ g \f$ above, \f$ a \f$ = 0.5 m/s), wide enough not to switch on and off between control steps and exactly
  zero at rest:
  - visibility (actual image plane, division free):
    \f$ \frac{u_{min}-u_0}{f_x} n_z \le n_x \le \frac{u_{max}-u_0}{f_x} n_z \f$, same for y with v, p_y, f_y;
    violated whenever \f$ n_z \le 0 \f$;
  - time to collision: \f$ -\dot r \le r / t_{c,min} \f$ with \f$ \dot r = -n^T v_C \f$;
  - distance: \f$ r \ge r_{min} \f$;
  - tilt limit: \f$ \theta_k \le \theta_{max} \f$ on the tilt angle, C1 hinge exactly zero when feasible
    (\f$ \epsilon \f$ = 0.02 rad), weighted above every other penalty; plus a safety net (\e tiltSafety).

  The position and velocity terms of the last stage are multiplied by \e terminalWeight.

  Why \f$ Q_p = (1, 1, 20) \f$: when braking or accelerating is limited by the image bound (the tilt that keeps the
  target in view), extra thrust at that tilt and vertical motion (which also lowers the closing speed towards a target
  below) are the cheapest way to satisfy the TTC / distance penalty; with a weak vertical weight the vehicle climbed,
  the target sank out of the image, and once it was beneath the vehicle the visibility penalty pitched it over.
  (The tilt term is actually \f$ w_t\,\|2 \sin(\theta/2)\|^2 \f$ along \f$ (R e_z)_{xy} \f$, monotonic up to inverted.)

  Usage:
  \code
  vpServoNMPCConfig cfg;               // defaults of the stationary scenario
  cfg.horizon = 40;
  cfg.constraint = vpServoNMPCConfig::CONSTRAINT_DISTANCE;
  vpServoNMPC task(cfg);               // throws vpException if cfg is invalid
  \endcode
*/
class VISPNMPC_EXPORT vpServoNMPCConfig
{
public:
  //! Which range-related soft constraint is active.
  enum vpConstraintType : int // fixed underlying type: any int read from a file is a valid value, validate() rejects it
  {
    CONSTRAINT_NONE,    //!< no range constraint (the safety-distance row, weightSafetyDistance, stays)
    CONSTRAINT_TTC,     //!< time to collision, \f$ -\dot r \le r/t_{c,min} \f$ (default)
    CONSTRAINT_DISTANCE //!< distance, \f$ r \ge r_{min} \f$
  };
  //! Where the visibility constraint is evaluated.
  enum vpVisibilityType : int
  {
    VISIBILITY_OFF,    //!< no visibility constraint
    VISIBILITY_ACTUAL, //!< actual (tilted) image plane (default, the paper's proposal)
    VISIBILITY_VIRTUAL //!< virtual roll/pitch-free (yaw-only) camera, for the ablation
  };
  //! Which implementation minimises the horizon's least-squares problem with Ceres' Levenberg-Marquardt iteration.
  enum vpSolverType : int
  {
    //! Stage-wise linear algebra (default): the iteration of Ceres' Levenberg-Marquardt with the same options, the
    //! step (J^T J + D) du = -J^T r by a Riccati recursion over the stages, O(N) per iteration, allocation free
    //! (doc/nmpc.md, "Solver"). A solve whose stage-wise step fails (a non-finite value, a stage block not positive
    //! definite) is handed to ceres::Solve() from the same warm start (vpServoNMPCSummary::ceresFallback).
    SOLVER_STRUCTURED,
    SOLVER_CERES //!< the reference: ceres::Solve() on the dense horizon block (DENSE_NORMAL_CHOLESKY), O(N^3)
  };
  //! What computeControlLaw() without a measurement does.
  enum vpOutageMode : int
  {
    OUTAGE_REPLAY,   //!< play the stored control sequence in order (the paper)
    OUTAGE_PROPAGATE //!< propagate the feature with the model from the applied controls and keep solving (default)
  };

  //! Throws vpException (vpServoException) with a clear message if any parameter is invalid.
  void validate() const;
  /*!
    With the safety-distance row on (\e weightSafetyDistance > 0), throws vpServoException unless the desired relative
    position \p p_star (world-aligned, from the body origin) keeps the camera farther than distanceMin +
    safetyDistanceMargin at a level attitude, \f$ |p^* - p_{BC}| > r_{min} + m_s \f$: below, the row and the
    position objective would pull against each other. A consistency check of the task, not of a field: validate()
    leaves it out (a program may set p* later, as buildFrom() does); vpNMPCSolver (and so vpServoNMPC) makes it on
    \e desiredRelativePosition when built or reconfigured and on every p* set later.
  */
  void checkSafetyFloor(const vpColVector &p_star) const;

  /*!
    The camera part of the configuration, the same for every program: intrinsics \e cam, extrinsics from
    \e bMc (\f$ p_{BC} \f$ its translation, \f$ R_{BC} \f$ its rotation), the image bound \f$ [u_{min}, u_{max}]
    \times [v_{min}, v_{max}] \f$ (pixels) and the desired relative position for a camera-to-target range \e rStar
    (m, > 0) with the target straight ahead: \f$ p^* = (r^* + p_{BC,x}, 0, 0) \f$, since \f$ p \f$ is measured
    from the body origin while ranges (and every metric) are the camera's. The other fields keep their values.
    Throws vpServoException (configuration unchanged) if the result is invalid.
    \code
    vpServoNMPCConfig cfg;
    cfg.buildFrom(cam, bMc, 97.5, 654.5, 72, 408, 2.0); // p* = (2.1, 0, 0) for a camera 0.1 m ahead
    \endcode
  */
  void buildFrom(const vpCameraParameters &cam, const vpHomogeneousMatrix &bMc, double uMin, double uMax, double vMin,
                 double vMax, double rStar);

  // Horizon
  unsigned int horizon = 20; //!< N, number of control intervals
  double dt = 0.05;          //!< control step \f$\Delta t\f$ in s

  // Camera
  //! Intrinsics: fx = fy = 448.1, u0 = 376, v0 = 240 by default (752x480 px, 80 deg HFOV).
  vpCameraParameters cam{448.1, 448.1, 376.0, 240.0};
  double boundUMin = 376.0 - 278.5; //!< image bound, pixels (97.5: a 557 px wide bound centred in 752)
  double boundUMax = 376.0 + 278.5; //!< image bound, pixels (654.5)
  double boundVMin = 240.0 - 168.0; //!< image bound, pixels (72: a 336 px high bound centred in 480)
  double boundVMax = 240.0 + 168.0; //!< image bound, pixels (408)
  vpColVector p_BC{0.1, 0.0, 0.0};  //!< camera origin in the body frame, m
  //! Camera axes in the body frame (front looking: z_C = x_B, x_C = -y_B, y_C = -z_B).
  vpRotationMatrix R_BC{0, 0, 1, -1, 0, 0, 0, -1, 0};

  // Weights (all >= 0)
  vpColVector weightPosition{1.0, 1.0, 20.0}; //!< \f$ Q_p \f$ diagonal (see the class description)
  vpColVector weightVelocity{0.2, 0.2, 0.2};  //!< \f$ Q_v \f$ diagonal
  double weightTilt = 5.0;                    //!< \f$ w_t \f$ on the horizontal components of the body z axis
  double weightPerception = 1.0;              //!< \f$ w_s \f$ on \f$ (n_x/n_z)^2 \f$
  double weightThrust = 0.05;                 //!< on \f$ (c - g)^2 \f$
  vpColVector weightRates{0.2, 0.2, 0.2};     //!< on \f$ \omega_B^2 \f$ (damps the step-to-step pitch chattering)
  double weightVisibility = 3.0e5;            //!< visibility penalty w (the violation is in normalised image units)
  double weightTtc = 500.0;                   //!< TTC penalty w (violation in m/s)
  double weightDistance = 500.0;              //!< distance penalty w (violation in m)
  double terminalWeight = 1.0;                //!< factor on the last stage's position and velocity terms
  //! Tilt-limit penalty w on \f$ \phi(\theta - \theta_{max})^2 \f$, \f$ \theta = \mathrm{atan2}(|(R_{WB} e_z)_{xy}|,
  //! (R_{WB} e_z)_z) \f$ the tilt angle in rad; it must dominate the bounded visibility penalty, so that the plan
  //! never trades a flip for visibility.
  double weightTiltLimit = 1.0e8;
  double tiltMax = 45.0 * M_PI / 180.0; //!< \f$ \theta_{max} \f$ of the tilt-limit penalty, rad, in (0, pi)
  //! Safety net: when the measured tilt or the tilt of any predicted stage exceeds this angle (rad), the solve is
  //! rejected, a levelling command is returned (status STATUS_TILT_GUARD) and the plan is reset to hover so that the
  //! next warm start does not carry it. Set it to pi or more to disable.
  double tiltSafety = 75.0 * M_PI / 180.0;

  // Constraints
  vpConstraintType constraint = CONSTRAINT_TTC;    //!< the range-related soft constraint
  vpVisibilityType visibility = VISIBILITY_ACTUAL; //!< where visibility is evaluated
  double tcMin = 2.0;                              //!< minimum time to collision \f$ t_{c,min} \f$, s
  //! \f$ r_{min} \f$ of the distance constraint, m: a safety distance that keeps the vehicle from coming too close,
  //! below the standoff (the default desired range is 2 m); the standoff itself is the position objective's job, so
  //! an approach may overshoot the standoff down to \f$ r_{min} \f$. vpServoNMPCTracking also keeps its standoff
  //! this far plus the estimate's uncertainty (vpServoNMPCTrackingConfig::standoffConfidence).
  double distanceMin = 1.0;
  //! Safety-distance penalty w on \f$ c_\epsilon(r_{min} + m_s - r)^2 \f$ at every stage, beside the range
  //! constraint whichever it is (\f$ c_\epsilon \f$ the exact-zero C1 hinge of width 0.05 m, \f$ m_s \f$ =
  //! safetyDistanceMargin, violation in m): zero while the plan keeps more than distanceMin + margin. Weighted far
  //! above the visibility penalty and below the tilt limit's, a plan that would come closer than that gives up the
  //! image bound before the distance (brakes past the bound's pitch, or steps aside), but never flips for it; 0
  //! disables it (doc/design.md, "Tracking a moving target").
  double weightSafetyDistance = 1.0e7;
  //! \f$ m_s \f$, m, >= 0: what the plan keeps above distanceMin, for what the prediction misses within a step.
  double safetyDistanceMargin = 0.15;

  // Actuation limits (hard bounds of the decision variables)
  double thrustMin = 2.0;  //!< c_min, m/s^2
  double thrustMax = 20.0; //!< c_max, m/s^2
  double rateXYMax = 3.0;  //!< \f$ |\omega_x|, |\omega_y| \f$ limit, rad/s
  double rateZMax = 1.5;   //!< \f$ |\omega_z| \f$ limit, rad/s

  // Solver
  unsigned int maxIterations = 10; //!< Levenberg-Marquardt iteration cap per control step
  double maxSolveTime = 0.04;      //!< wall-time cap of one solve, s (below the 0.05 s control period)
  //! Solver: SOLVER_CERES gives the same iterates up to rounding, 4.5-7x slower at N = 20. maxIterations = 1 gives a
  //! real-time iteration: one Gauss-Newton / LM step per control period from the shifted plan (doc/nmpc.md,
  //! "Timing").
  vpSolverType solver = SOLVER_STRUCTURED;

  // Outage handling
  vpOutageMode outageMode = OUTAGE_PROPAGATE; //!< what computeControlLaw() without a measurement does
  double outageTimeout = 1.0;                 //!< after this many seconds without a measurement command a safe hover

  // Reference
  vpColVector desiredRelativePosition{2.0, 0.0, 0.0}; //!< constant \f$ p^* \f$, world-aligned, m

  //! Optional linear drag of the prediction model, body axes, 1/s: \f$ \dot v_W \mathrel{+}= -R_{WB} D R_{WB}^T v_W
  //! \f$, \f$ D = \mathrm{diag}(drag) \f$ (zero by default: the paper's model). Set it to the vehicle's drag to
  //! remove the steady lag when chasing a moving target.
  vpColVector drag{0.0, 0.0, 0.0};

  /*!
    With a per-stage target prediction (vpServoNMPC::setTargetPrediction()), reference the tilt and thrust terms to
    the attitude and thrust that give the vehicle the target's predicted acceleration \f$ a_{T,k} \f$ (on by default):
    the tilt term measures the body z axis from \f$ f_k / |f_k| \f$ and the thrust row is taken about
    \f$ |f_k| \f$, with the specific force \f$ f_k = a_{T,k} - g_W \f$ (its tilt capped at \e tiltMax / 2, its norm
    clamped to the thrust limits), \f$ a_{T,k} \f$ the finite difference of the predicted velocities over the step.
    Without it the level-hover references charge every manoeuvre that following an accelerating target needs, and
    the plan trades standoff for tilt (doc/nmpc.md, "Tracking a manoeuvring target").
  */
  bool followTargetAcceleration = true;
  //! Lag of the vehicle's body-rate loop, s, in [0, dt] (0 by default: the rates are reached at once, as the
  //! prediction model assumes). A real rate loop reaches a commanded rate only after a lag, so the state in which the
  //! new command starts to act is not the measured one: the solve then starts from the state predicted \f$\tau\f$ ahead
  //! with the command in force (the previous one), and the target prediction is re-timed by \f$\tau\f$. For a rate loop
  //! \f$\tau_m \ddot\omega + \dot\omega = K_p (\omega_c - \omega)\f$ (motor lag \f$\tau_m\f$, proportional gain
  //! \f$K_p\f$) the first-order equivalent lag is \f$1 / K_p\f$. Without it, riding the TTC constraint while braking
  //! made the pitch oscillate (doc/nmpc.md, "Actuation lag").
  double actuationDelay = 0.0;
  /*!
    Offset-free tracking (a policy setting of vpServoNMPC): time constant \f$ \tau_d \f$, s, of the estimate of the
    vehicle's unmodelled acceleration (0: off). Each call of the control law compares the measured velocity
    change since the previous call with the model's prediction from the command then issued,
    \f$ e = (v_k - v_{k-1}) / \Delta t - (g_W + c_{k-1} \bar z_B - \bar R D \bar R^T v_{k-1}) \f$ (\f$ \bar z_B
    \f$ the mean thrust axis of the two attitudes), low-passes it, \f$ \hat a_d \leftarrow \hat a_d + \frac{\Delta
    t}{\tau_d + \Delta t}(e - \hat a_d) \f$, caps its norm at \e disturbanceMax and adds it to the model of the
    next solve (vpNMPCSolver::setDisturbanceAcceleration()). A thrust constant or a mass a few percent off the
    nominal, or a drag mismatch, otherwise leave a steady offset and a lag behind a moving target. It assumes one call
    per control period \e dt (a longer gap restarts the estimate's difference, not its value).
  */
  double disturbanceTimeConstant = 1.0;
  //! Cap of the disturbance estimate's norm, m/s^2, in (0, vpStandardGravity].
  double disturbanceMax = 3.0;
};

#endif
