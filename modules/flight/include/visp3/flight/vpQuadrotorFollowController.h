/*
 * ViSP-NMPC: the cascaded follow controller a drone user flies without visual servoing (position -> velocity ->
 * attitude and thrust after the estimated target), a baseline of the NMPC. GPL-2.0-or-later.
 */
#ifndef VP_QUADROTOR_FOLLOW_CONTROLLER_H
#define VP_QUADROTOR_FOLLOW_CONTROLLER_H

#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/estimation/vpTargetMotionEstimator.h>
#include <visp3/quadrotor/vpQuadrotorController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>
#include <visp3/vispnmpc_config.h>

/*!
  \struct vpQuadrotorFollowOptions
  \ingroup group_flight
  \brief Gains of vpQuadrotorFollowController (the follow_* parameters of the flight programs). The defaults are
  the tuned set of \ref baselines "doc/baselines.md"; the actuation limits (thrust, body rates) and gravity come
  from the scenario.
*/
struct VISPNMPC_EXPORT vpQuadrotorFollowOptions
{
  double positionGain = 0.6;            //!< K_p [1/s]: relative position error -> approach velocity (follow_kp).
  double maxApproachSpeed = 4.0;        //!< Norm limit of the approach velocity K_p e_p [m/s] (follow_max_speed).
  double velocityGain = 6.0;            //!< K_v [1/s]: velocity error -> acceleration (follow_kv).
  double accelerationFeedForward = 0.5; //!< Fraction of the estimated target acceleration fed forward (follow_ka).
  double maxTilt = 0.3490658503988659;  //!< Tilt limit of the desired specific force [rad] (20 deg;
                                        //!< follow_max_tilt_deg).
  double attitudeGain = 8.0;            //!< K_R [1/s]: tilt error -> roll/pitch rates (follow_katt).
  double yawGain = 2.0;                 //!< K_psi [1/s]: yaw error towards the target -> yaw rate (follow_kyaw).
  double holdTimeout = 1.0;             //!< Follow the estimate this long after the last fused measurement [s]
                                        //!< (follow_hold); then brake to hover.
  double maxVelocityStd = 1.0;          //!< Use the estimated target velocity and acceleration once the
                                        //!< estimator's velocity std is at most this [m/s], else zero
                                        //!< (follow_max_vstd; the NMPC's est_max_vstd default).

  /*!
    Throws vpException::badValue naming the field (and its parameter) unless every gain is finite and > 0 and
    <= 1e6, maxApproachSpeed in (0, 100] m/s, accelerationFeedForward in [0, 1], maxTilt in (0, 80 deg],
    holdTimeout in [0, 100] s, maxVelocityStd in (0, 100] m/s.
  */
  void validate() const;
};

/*!
  \class vpQuadrotorFollowController
  \ingroup group_flight
  \brief The cascaded follow controller a drone user flies after a target without visual servoing (the structure of
  PX4's follow-target mode): a baseline that has the NMPC's target estimator but neither its prediction horizon nor
  its visibility term.

  Each control step propagates a vpTargetMotionEstimator (the NMPC's configuration,
  vpQuadrotorNMPCController::makeEstimatorConfig()) with the measured velocity and attitude and fuses the bearing and
  range measured \c latency_steps ago. From its relative position \f$p\f$ (target minus body origin, world axes),
  target velocity \f$v_T\f$ and acceleration \f$a_T\f$:
  1. Desired relative position: \f$p^* = d^*\,(\cos\psi_T, \sin\psi_T, 0)\f$, \f$d^* = r^* + p_{BC,x}\f$ (the camera
     at r* from the target, level with it), \f$\psi_T = \mathrm{atan2}(p_y, p_x)\f$ the direction of the target.
  2. Position loop: \f$v_d = v_T + \mathrm{sat}_{v_{max}}(K_p (p - p^*))\f$ (the approach velocity norm-limited);
     \f$v_T\f$ and \f$a_T\f$ count as zero while the estimator's velocity std exceeds \c maxVelocityStd.
  3. Velocity loop: \f$a_d = K_v (v_d - v_W) + k_a a_T\f$.
  4. Thrust and attitude: \f$f = a_d + g e_z\f$, \f$f_z \ge 0.3 g\f$, its tilt limited to \c maxTilt;
     \f$c = f \cdot z_B\f$ clamped to [0, \c thrust_max], \f$\omega_B = K_R R^\top \theta(z_B \to f/\|f\|) +
     \dot\psi_d R^\top e_z\f$, roll/pitch rates clamped to \c rate_xy_max.
  5. Yaw towards the target: \f$\dot\psi_d = K_\psi\,\mathrm{wrap}(\psi_T - \psi) + \dot\psi_T\f$ with the bearing
     rate \f$\dot\psi_T = (p \times (v_T - v_W))_z / (p_x^2 + p_y^2)\f$, clamped to \c rate_z_max.
  Before the estimate is trustworthy, and once no measurement was fused for \c holdTimeout, it brakes to hover
  (\f$a_d = -K_v v_W\f$, no yaw rate). The gains and how they were chosen: \ref baselines "doc/baselines.md".

  \code
  vpQuadrotorScenario sc("gate");
  vpQuadrotorFollowController follow(sc);        // tuned defaults, the NMPC's estimator
  std::vector<vpFlightRecord> log = sc.run(follow);
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorFollowController : public vpQuadrotorController
{
public:
  /*!
    Follows in \e sc with the gains \e options and the estimator configuration \e estimator (typically
    vpQuadrotorNMPCController::makeEstimatorConfig(sc)).
    \exception vpException::badValue on invalid scenario options, gains or estimator configuration, or a scenario
    latency above the estimator's maxLatencySteps.
  */
  vpQuadrotorFollowController(const vpQuadrotorScenario &sc, const vpQuadrotorFollowOptions &options,
                              const vpTargetMotionEstimatorConfig &estimator);
  //! The same with the NMPC's estimator configuration of \e sc (vpQuadrotorNMPCController::makeEstimatorConfig()).
  explicit vpQuadrotorFollowController(const vpQuadrotorScenario &sc,
                                       const vpQuadrotorFollowOptions &options = vpQuadrotorFollowOptions());

  /*!
    [c, wx, wy, wz] for the next control period, within the scenario's limits.
    \exception vpException::badValue on a non-finite velocity, attitude or time (the controller keeps its state).
  */
  vpColVector computeCommand(const vpQuadrotorObservation &obs, double t) override;
  //! True when the last command followed a trustworthy estimate updated within \c holdTimeout.
  bool lastSolveOk() const override { return m_lastOk; }
  //! "follow".
  std::string name() const override { return "follow"; }
  //! Forgets the target estimate.
  void reset() override;

  //! Velocity reference \f$v_d\f$ of the last command in W [m/s] (3); zero while braking.
  vpColVector getVelocityReference() const { return m_vRef_W; }
  //! Yaw-rate reference of the last command [rad/s].
  double getYawRateReference() const { return m_yawRateRef; }
  //! Gains in use.
  const vpQuadrotorFollowOptions &getOptions() const { return m_options; }
  //! The target estimator.
  const vpTargetMotionEstimator &estimator() const { return m_estimator; }

private:
  vpQuadrotorFollowOptions m_options;
  vpTargetMotionEstimator m_estimator;
  unsigned int m_latencySteps;
  double m_dt;
  double m_standoff; //!< d* = r* + p_BC,x [m]
  double m_thrustMax, m_rateXYMax, m_rateZMax, m_gravity;
  vpColVector m_vRef_W;
  double m_yawRateRef = 0.0;
  bool m_lastOk = false;
};

#endif
