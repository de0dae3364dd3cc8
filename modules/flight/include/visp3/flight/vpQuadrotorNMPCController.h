/*
 * ViSP-NMPC: vpServoNMPCTracking behind the simulator's controller interface. GPL-2.0-or-later.
 */
#ifndef VP_QUADROTOR_NMPC_CONTROLLER_H
#define VP_QUADROTOR_NMPC_CONTROLLER_H

#include <optional>

#include <visp3/nmpc/vpServoNMPCTracking.h>
#include <visp3/quadrotor/vpQuadrotorController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpQuadrotorNMPCController
  \ingroup group_flight
  \brief Flies vpServoNMPCTracking (vpServoNMPC + vpTargetMotionEstimator) in a vpQuadrotorScenario (scenario runner,
  Monte-Carlo, recorder).

  The configuration is the library's (vpServoNMPCTrackingConfig, changed by the <tt>--set</tt> parameters of the
  programs, doc/simulator.md); makeConfig() replaces only what belongs to the simulated vehicle and camera:
  intrinsics, image bound (centred, \c bound_w x \c bound_h px), extrinsics from the simulated camera's
  \f$ {}^B M_C \f$ (tilt included), \f$ r^* \f$ (vpServoNMPCConfig::buildFrom()), the control period, the vehicle
  limits (\c rate_xy_max, \c rate_z_max, \c thrust_max), the nominal vehicle's linear drag, the actuation lag of its
  body-rate loop (\f$ \min(\Delta t, 1 / K_p) \f$ unless \c nmpc_actuation_delay is given), and the measurement
  noise the estimator assumes (the scenario's \c pixel_noise, \c range_noise and \c velocity_noise with floors of
  kPixelNoiseFloor px and kRangeNoiseFloor) and the latency it must hold (\c latency_steps).

  Each control step calls vpServoNMPCTracking once: with the observation's bearing and range, measured
  \c latency_steps steps ago, or without a measurement. When the scenario shares the true target velocity
  (\c share_target_velocity = 1) the horizon holds it instead of the estimator's prediction
  (vpServoNMPCTracking::setTargetVelocity()).

  lastSolveOk() is false when the step had no fresh measurement, or the task fell back to its previous plan, hovered
  or levelled (vpServoNMPCTracking::lastSolveOk()).

  \code
  vpQuadrotorScenario sc("gate");
  vpServoNMPCTrackingConfig cfg;                 // library defaults
  cfg.task.constraint = vpServoNMPCConfig::CONSTRAINT_DISTANCE;
  vpQuadrotorNMPCController nmpc(sc, vpQuadrotorNMPCController::makeConfig(sc, cfg));
  std::vector<vpFlightRecord> log = sc.run(nmpc);
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorNMPCController : public vpQuadrotorController
{
public:
  //! Flies \e sc with makeConfig(sc): the library defaults with the scenario's vehicle and camera.
  explicit vpQuadrotorNMPCController(const vpQuadrotorScenario &sc);
  /*!
    Flies \e sc with \e cfg as it is, typically makeConfig(sc, ...) with a few fields changed.
    Throws vpException on an invalid configuration.
  */
  vpQuadrotorNMPCController(const vpQuadrotorScenario &sc, const vpServoNMPCTrackingConfig &cfg);

  /*!
    \e cfg with the scenario's vehicle and camera fields (see the class description); \e actuationDelay (s, in
    [0, 1]) replaces the body-rate loop's lag when given.
    \exception vpException::badValue on invalid scenario options or \e cfg (the safety distance
    vpServoNMPCConfig::distanceMin must be below r* under CONSTRAINT_DISTANCE).
  */
  static vpServoNMPCTrackingConfig makeConfig(const vpQuadrotorScenario &sc,
                                              const vpServoNMPCTrackingConfig &cfg = vpServoNMPCTrackingConfig(),
                                              std::optional<double> actuationDelay = std::nullopt);

  /*!
    The target estimator's configuration of makeConfig(sc, cfg, actuationDelay) with the task's camera and control
    period (as vpServoNMPCTracking runs it): the estimator the baselines "ibvs-est" and "follow" get.
    \exception vpException::badValue as makeConfig().
  */
  static vpTargetMotionEstimatorConfig
  makeEstimatorConfig(const vpQuadrotorScenario &sc, const vpServoNMPCTrackingConfig &cfg = vpServoNMPCTrackingConfig(),
                      std::optional<double> actuationDelay = std::nullopt);

  /*!
    [c, wx, wy, wz] from a fresh measurement (bearing + range) or, without one, the outage behaviour of
    vpServoNMPCTracking. Throws vpException on non-finite observations; nothing is changed then.
  */
  vpColVector computeCommand(const vpQuadrotorObservation &obs, double t) override;
  bool lastSolveOk() const override { return m_tracking.lastSolveOk(); }
  //! True when the last solve was finished by ceres::Solve() after the stage-wise step failed.
  bool lastSolveUsedFallback() const override { return m_tracking.getLastSolveSummary().ceresFallback; }
  //! "nmpc".
  std::string name() const override { return "nmpc"; }
  //! Forgets the plan and the target estimate.
  void reset() override { m_tracking.reset(); }

  //! The tracking (task, estimator, summary).
  const vpServoNMPCTracking &tracking() const { return m_tracking; }

  //! Smallest pixel noise the estimator assumes [px]: detection is never exact. Rendered AprilTag detection measured
  //! 0.05-0.12 px std of the tag centre (gate and moving scenarios), so this floor is conservative by ~4x.
  static constexpr double kPixelNoiseFloor = 0.5;
  //! Smallest relative range noise the estimator assumes. Rendered AprilTag pose ranges measured 0.05-0.18 % std
  //! (max 1 %); a larger floor makes the estimator lag an accelerating target (gate: mean range error 0.36 m with
  //! 2 %, 0.22 m with 0.5 %).
  static constexpr double kRangeNoiseFloor = 0.005;

private:
  vpServoNMPCTracking m_tracking;
  unsigned int m_latencySteps = 0;
};

#endif
