/*
 * ViSP-NMPC: vpServoNMPC behind the simulator's controller interface. GPL-2.0-or-later.
 */
#ifndef VP_QUADROTOR_NMPC_CONTROLLER_H
#define VP_QUADROTOR_NMPC_CONTROLLER_H

#include <deque>
#include <utility>

#include <visp3/estimation/vpTargetMotionEstimator.h>
#include <visp3/flight/vpQuadrotorNMPCOptions.h>
#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/quadrotor/vpQuadrotorController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpQuadrotorNMPCController
  \ingroup group_flight
  \brief Flies vpServoNMPC in a vpQuadrotorScenario (scenario runner, Monte-Carlo, recorder).

  The task is configured from the scenario (vpQuadrotorScenarioOptions) and the adapter's options
  (vpQuadrotorNMPCOptions, vpQuadrotorTargetEstimatorOptions; the parameter names below are those of their fields):
  intrinsics, image bound (centred, \c bound_w x \c bound_h px), extrinsics \f$(p_{BC}, R_{BC})\f$ from the
  simulated camera's \f$ {}^B M_C \f$ (tilt included) and the desired relative position
  \f$ p^* = (r^* + p_{BC,x}, 0, 0) \f$ through vpServoNMPCConfig::buildFrom() (so that the camera-to-target range,
  which every metric uses, settles at \f$ r^* \f$), the vehicle limits, \f$ t_{c,min} \f$, the constraint and
  visibility choices and the horizon (\c nmpc_horizon).

  <b>Target motion</b> (\c nmpc_motion_comp = 1, default): without localisation the target's motion is not measured,
  but it is observable from the measurements through the attitude-compensated relative position
  \f$ p = R_{WB}(R_{BC}\, n\, r + p_{BC}) \f$, whose rate is \f$ v_T - v_W \f$.
  - \c nmpc_target_model = \c estimator (default): a vpTargetMotionEstimator (IMM of a Singer acceleration model,
    acceleration std \c est_sigma_a_quiet, time constant \c est_tau, and one harmonic-acceleration model that
    follows the target's frequency from 1 rad/s, averaging time \c est_freq_tau (\c est_adaptive = 0: the fixed bank
    at 0.7 and 1.4 rad/s), jerk noise \c est_sigma_jh: MOTION_MANOEUVRE_HARMONIC, see doc/target_estimation.md
    "Harmonic models" and "Adaptive frequency";
    and a rest model, \c est_rest, position random walk \c est_sigma_rest, entered at \c est_rest_entry: "Rest model";
    \c est_model = \c jerk: a Singer jerk model instead, jerk std 10 m/s^3; measurement noise from the scenario's \c
  pixel_noise and \c range_noise with floors of kPixelNoiseFloor px and kRangeNoiseFloor, vehicle-velocity noise from \c
  velocity_noise) is propagated every control step with the measured vehicle velocity and attitude and updated with each
  fresh measurement. The task then plans from the filtered relative position brought to the present (bearing and range
  re-derived with the current attitude) and with the estimator's mean prediction of the target over the horizon
  (vpServoNMPC::setTargetPrediction), once the estimator's target-velocity std
  (vpTargetMotionEstimator::getVelocityStd()) is at most \c est_max_vstd (1 m/s): before, in the first second after
  the first measurement or after a long outage, the horizon plans for a target at rest rather than chase a velocity
  that uncertain (it lost moving targets in the randomised campaign, doc/robustness.md). During a detection outage the
  task keeps planning from the estimator's prediction while it is trustworthy
  (vpTargetMotionEstimator::isTrustworthy()); after that it falls back to the task's own outage behaviour.
  - \c nmpc_target_model = \c lowpass: the earlier estimate, kept for comparison: p differentiated between
    consecutive fresh measurements, low-pass filtered (time constant \c kTau), given to the task as a constant
    velocity (vpServoNMPC::setTargetVelocity); the task plans from the raw measurement.
  When the scenario shares the true target velocity (\c share_target_velocity = 1) that value is used instead, held
  constant over the horizon.

  <b>Measurement latency</b> (\c latency_steps = L of the scenario, a calibrated camera-pipeline delay): a measurement
  that arrives at step k was taken at step k − L, while the vehicle velocity and attitude (IMU/VIO) are current. The
  estimator fuses it at the time it was taken (with the attitude of that time) and predicts it to the present. In
  the \c lowpass mode the adapter instead keeps the last L + 1 vehicle states and moves the measured relative
  position to the present: \f$ p_k = R_{WB,k-L}(R_{BC} n r + p_{BC}) + \sum_{j=k-L}^{k-1} (v_T - v_{W,j})\,\Delta t
  \f$, then \f$ n r = R_{BC}^T (R_{WB,k}^T p_k - p_{BC}) \f$. Without either the NMPC plans from a stale bearing
  and, with an aggressive plan, loses the target (measured: gate with L = 1 visible 0.09).

  lastSolveOk() is false when the task fell back to its previous plan, hovered after an outage, or had no fresh
  measurement.

  \code
  vpQuadrotorScenario sc("stationary");
  vpQuadrotorNMPCOptions o;
  o.constraint = vpServoNMPCConfig::CONSTRAINT_DISTANCE;
  vpQuadrotorNMPCController nmpc(sc, o);
  std::vector<vpFlightRecord> log = sc.run(nmpc);
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorNMPCController : public vpQuadrotorController
{
public:
  //! Configures the task with makeConfig(sc, o); throws vpException on an invalid scenario or options.
  explicit vpQuadrotorNMPCController(const vpQuadrotorScenario &sc,
                                     const vpQuadrotorNMPCOptions &o = vpQuadrotorNMPCOptions(),
                                     const vpQuadrotorTargetEstimatorOptions &e = vpQuadrotorTargetEstimatorOptions());

  /*!
    Flies \e sc with an explicit task configuration, typically makeConfig(sc, o) with a few fields changed (e.g.
    \c maxSolveTime); \e o still chooses the target-motion model and \e e the estimator's.
    Throws vpException on an invalid configuration.
  */
  vpQuadrotorNMPCController(const vpQuadrotorScenario &sc, const vpServoNMPCConfig &cfg,
                            const vpQuadrotorNMPCOptions &o = vpQuadrotorNMPCOptions(),
                            const vpQuadrotorTargetEstimatorOptions &e = vpQuadrotorTargetEstimatorOptions());

  /*!
    The task configuration that matches the scenario (camera, bound, extrinsics, p*, vehicle limits) and the
    options \e o (constraint, visibility, horizon, solver...).
    \exception vpException::badValue on invalid scenario options or \e o (rMin must be below r* under
    CONSTRAINT_DISTANCE).
  */
  static vpServoNMPCConfig makeConfig(const vpQuadrotorScenario &sc,
                                      const vpQuadrotorNMPCOptions &o = vpQuadrotorNMPCOptions());

  /*!
    [c, wx, wy, wz] from a fresh measurement (feature + range) or, without one, the task's outage behaviour.
    Throws vpException on non-finite observations; the task keeps its last good state.
  */
  vpColVector computeCommand(const vpQuadrotorObservation &obs, double t) override;
  //! True when the last command came from a converged or capped solve on a fresh measurement (not a fallback,
  //! an outage hover or the tilt guard).
  bool lastSolveOk() const override { return m_ok; }
  //! "nmpc".
  std::string name() const override { return "nmpc"; }
  //! Forgets the plan and the target-velocity estimate.
  void reset() override;

  //! The wrapped task (read-only: summaries, predictions).
  const vpServoNMPC &task() const { return m_task; }
  //! Current target-velocity estimate in W [m/s] (zero before the first measurements).
  vpColVector getTargetVelocityEstimate() const;
  //! The target-motion estimator (\c nmpc_target_model = estimator).
  const vpTargetMotionEstimator &estimator() const { return m_estimator; }
  //! The estimator configuration that matches the scenario (camera, extrinsics, noise) and the motion-model options.
  static vpTargetMotionEstimatorConfig
  makeEstimatorConfig(const vpQuadrotorScenario &sc,
                      const vpQuadrotorTargetEstimatorOptions &o = vpQuadrotorTargetEstimatorOptions());

  //! Low-pass time constant of the target-velocity estimate of the \c lowpass mode [s].
  static constexpr double kTau = 0.4;
  //! Smallest pixel noise the estimator assumes [px]: detection is never exact. Rendered AprilTag detection measured
  //! 0.05-0.12 px std of the tag centre (gate and moving scenarios), so this floor is conservative by ~4x.
  static constexpr double kPixelNoiseFloor = 0.5;
  //! Smallest relative range noise the estimator assumes. Rendered AprilTag pose ranges measured 0.05-0.18 % std
  //! (max 1 %); a larger floor makes the estimator lag an accelerating target (gate: mean range error 0.36 m with
  //! 2 %, 0.22 m with 0.5 %).
  static constexpr double kRangeNoiseFloor = 0.005;

private:
  vpColVector commandLowPass(const vpQuadrotorObservation &obs);
  vpColVector commandEstimator(const vpQuadrotorObservation &obs);
  void updateTargetVelocity(const vpQuadrotorObservation &obs);
  //! Brings a measurement taken latency steps ago to the present (bearing and range, camera frame).
  void compensateLatency(const vpQuadrotorObservation &obs, vpColVector &n_C, double &r) const;

  vpServoNMPC m_task;
  vpTargetMotionEstimator m_estimator;
  bool m_useEstimator;
  vpColVector m_p_BC;
  vpRotationMatrix m_R_BC;
  bool m_estimateTargetVelocity;
  bool m_havePrev = false;
  double m_tPrev = 0.0;
  vpColVector m_pPrev; // previous relative position, world-aligned axes
  vpColVector m_vT_W;
  unsigned int m_latencySteps = 0;
  double m_dt = 0.05;
  double m_maxPredictionVelocityStd = 1.0; // vpQuadrotorTargetEstimatorOptions::maxPredictionVelocityStd
  std::deque<std::pair<vpColVector, vpRotationMatrix>> m_history; // (v_W, R_WB), newest last, latency + 1 entries
  bool m_ok = false;
  double m_sinceMeasurement = 0.0; // time since the last valid measurement (estimator mode), s
};

#endif
