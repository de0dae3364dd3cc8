/*
 * ViSP-NMPC: the classical IBVS baseline fed the NMPC's target-motion estimate. GPL-2.0-or-later.
 */
#ifndef VP_QUADROTOR_IBVS_EST_CONTROLLER_H
#define VP_QUADROTOR_IBVS_EST_CONTROLLER_H

#include <string>

#include <visp3/estimation/vpTargetMotionEstimator.h>
#include <visp3/quadrotor/vpQuadrotorController.h>
#include <visp3/quadrotor/vpQuadrotorIbvsController.h>
#include <visp3/quadrotor/vpQuadrotorIbvsGains.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>
#include <visp3/vispnmpc_config.h>

/*!
  \struct vpQuadrotorIbvsEstOptions
  \ingroup group_flight
  \brief Gains of vpQuadrotorIbvsEstController (the ibvs_est_* parameters of the flight programs): the tuned gains of
  the IBVS cascade (defaults: \ref baselines "doc/baselines.md"); the other vpQuadrotorIbvsGains fields keep their
  defaults, the limits come from the scenario.
*/
struct VISPNMPC_EXPORT vpQuadrotorIbvsEstOptions
{
  double lambdaZero = 2.0;             //!< Servo gain at zero error [1/s] (ibvs_est_lambda0).
  double lambdaInfinity = 0.3;         //!< Servo gain at large error [1/s] (ibvs_est_lambda_inf).
  double lambdaSlope = 5.0;            //!< Slope of the adaptive gain at zero error (ibvs_est_lambda_slope).
  double velocityGain = 5.0;           //!< K_v [1/s] (ibvs_est_kv).
  double maxTilt = 0.3490658503988659; //!< Tilt limit of the thrust direction [rad] (20 deg; ibvs_est_max_tilt_deg).
  double maxSpeed = 6.0;               //!< Norm limit of the servo's velocity reference [m/s] (ibvs_est_max_speed).
  double holdTimeout = 1.0;            //!< Feed the estimate forward (and hold the reference) this long after the
                                       //!< last fused measurement [s] (ibvs_est_hold); then brake to hover.
  double maxVelocityStd = 1.0;         //!< Feed the estimate forward once the estimator's velocity std is at most
                                       //!< this [m/s] (ibvs_est_max_vstd; the NMPC's est_max_vstd default).

  /*!
    Throws vpException::badValue naming the field (and its parameter) unless every gain is finite, > 0 and <= 1e6,
    maxTilt in (0, 80 deg], maxSpeed in (0, 100] m/s, holdTimeout in [0, 100] s, maxVelocityStd in (0, 100] m/s.
  */
  void validate() const;
  /*!
    The gains of the IBVS cascade in \e sc: vpQuadrotorIbvsGains' defaults, these gains, the scenario's limits
    (vpQuadrotorScenario::ibvsGains()), the error-drift term off and the target-velocity feed-forward on.
  */
  vpQuadrotorIbvsGains ibvsGains(const vpQuadrotorScenario &sc) const;
};

/*!
  \class vpQuadrotorIbvsEstController
  \ingroup group_flight
  \brief The classical IBVS baseline (vpQuadrotorIbvsController) whose moving-target term is the NMPC's target
  estimate: it separates what the estimator buys from what the predictive controller buys.

  Each control step propagates a vpTargetMotionEstimator (the NMPC's configuration,
  vpQuadrotorNMPCController::makeEstimatorConfig()) and fuses the bearing and range measured \c latency_steps ago;
  the IBVS cascade then runs on the same measurement with the estimated target velocity \f$\hat v_T\f$ fed forward
  into its velocity loop, \f$a = K_v (v_{ref} + \hat v_T - v_W)\f$, instead of its differentiated-error term
  (which is off). The feed-forward is zero until the estimate is trustworthy and its velocity std at most
  \c maxVelocityStd, and once no measurement was fused for \c holdTimeout (the IBVS then brakes to hover as it does
  without measurements).

  \code
  vpQuadrotorScenario sc("gate");
  vpQuadrotorIbvsEstController ibvsEst(sc); // tuned gains, the NMPC's estimator
  std::vector<vpFlightRecord> log = sc.run(ibvsEst);
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorIbvsEstController : public vpQuadrotorController
{
public:
  /*!
    The IBVS of \e sc with the gains \e options, fed by an estimator configured by \e estimator (typically
    vpQuadrotorNMPCController::makeEstimatorConfig(sc)).
    \exception vpException::badValue on invalid scenario options, gains or estimator configuration, or a scenario
    latency above the estimator's maxLatencySteps.
  */
  vpQuadrotorIbvsEstController(const vpQuadrotorScenario &sc, const vpQuadrotorIbvsEstOptions &options,
                               const vpTargetMotionEstimatorConfig &estimator);
  //! The same with the NMPC's estimator configuration of \e sc (vpQuadrotorNMPCController::makeEstimatorConfig()).
  explicit vpQuadrotorIbvsEstController(const vpQuadrotorScenario &sc,
                                        const vpQuadrotorIbvsEstOptions &options = vpQuadrotorIbvsEstOptions());

  /*!
    [c, wx, wy, wz] for the next control period.
    \exception vpException::badValue on a non-finite observation (the controller keeps its state).
  */
  vpColVector computeCommand(const vpQuadrotorObservation &obs, double t) override;
  //! True when the last command came from a fresh, usable measurement.
  bool lastSolveOk() const override { return m_ibvs.lastSolveOk(); }
  //! "ibvs-est".
  std::string name() const override { return "ibvs-est"; }
  //! Forgets the target estimate and the IBVS's held reference.
  void reset() override;

  //! The target-velocity feed-forward of the last command in W [m/s] (3); zero when none.
  vpColVector getTargetVelocityFeedForward() const { return m_feedForward; }
  //! The IBVS cascade.
  const vpQuadrotorIbvsController &ibvs() const { return m_ibvs; }
  //! The target estimator.
  const vpTargetMotionEstimator &estimator() const { return m_estimator; }
  //! Gains in use.
  const vpQuadrotorIbvsEstOptions &getOptions() const { return m_options; }

private:
  vpQuadrotorIbvsEstOptions m_options;
  vpQuadrotorIbvsController m_ibvs;
  vpTargetMotionEstimator m_estimator;
  unsigned int m_latencySteps;
  double m_dt;
  vpColVector m_feedForward;
};

#endif
