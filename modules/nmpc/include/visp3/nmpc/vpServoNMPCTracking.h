/*
 * vpServoNMPCTracking: vpServoNMPC and vpTargetMotionEstimator flying together after a moving target.
 * GPL-2.0-or-later.
 */
#ifndef VP_SERVO_NMPC_TRACKING_H
#define VP_SERVO_NMPC_TRACKING_H

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/estimation/vpTargetMotionEstimator.h>
#include <visp3/estimation/vpTargetMotionEstimatorConfig.h>
#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/nmpc/vpServoNMPCConfig.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/vispnmpc_config.h>

/*!
  \struct vpServoNMPCTrackingConfig
  \ingroup group_nmpc
  \brief Configuration of vpServoNMPCTracking: the task's, the estimator's, and the one setting of their coupling.
  Every default is the configuration the scenario runner and the Monte-Carlo campaigns fly; a program sets only what
  belongs to its camera and vehicle (buildFrom(), the limits, the actuation delay, the sensor noise).

  The estimator's \e dt, \e cam, \e p_BC and \e R_BC are always those of the task (copied by vpServoNMPCTracking), so
  the camera is given once, in \e task.
*/
struct VISPNMPC_EXPORT vpServoNMPCTrackingConfig
{
  vpServoNMPCConfig task;                  //!< the horizon problem and the task's policy (outage, safe hover)
  vpTargetMotionEstimatorConfig estimator; //!< the target's motion model and the measurement noise
  /*!
    The horizon plans with the estimator's prediction of the target once its target-velocity std
    (vpTargetMotionEstimator::getVelocityStd()) is at most this [m/s], > 0 (default 1), and for a target at rest
    before: in the first second after the first measurement, or after a long outage, the velocity is known only to
    its prior (~3 m/s), and a plan that chased it ran sideways at 5-7 m/s and lost the target.
  */
  double maxPredictionVelocityStd = 1.0;
  /*!
    Standoff under uncertainty (see \ref design "doc/design.md", "Tracking a moving target"): each period the task's
    desired relative position \f$ p^* \f$ is lengthened along itself to the standoff
    \f$ r_s = \max(|p^*|, r_{min} + \kappa\,(\sigma_p + T \sigma_v)) \f$, with \f$ \sigma_p, \sigma_v \f$ the
    estimator's standard deviations of the target's position and velocity along the line of sight
    (vpTargetMotionEstimator::getLineOfSightStd()), \f$ r_{min} \f$ = vpServoNMPCConfig::distanceMin, \f$ \kappa
    \f$ this confidence factor (>= 0; 0: the standoff is always \f$ |p^*| \f$) and \f$ T \f$ =
    standoffLookahead. While the estimate is uncertain (the approach, before the target's motion is known, a dropout
    during a manoeuvre) the vehicle stays back by the distance the target could come closer than predicted; once it
    is known, \f$ r_s = |p^*| \f$.
  */
  double standoffConfidence = 1.5;
  //! \f$ T \f$ of the standoff [s], >= 0: the time over which the velocity uncertainty is taken to act.
  double standoffLookahead = 2.0;
  //! Largest standoff the margin can ask for [m] (\f$ |p^*| \f$ itself is kept if larger).
  static constexpr double kMaxStandoff = 1.0e5;

  /*!
    The camera part, as vpServoNMPCConfig::buildFrom() (intrinsics, extrinsics \e bMc, image bound in pixels,
    desired camera-to-target range \e rStar), with the control period \e dt (s, > 0) of the loop.
    Throws vpServoException (configuration unchanged) if the result is invalid.
  */
  void buildFrom(const vpCameraParameters &cam, const vpHomogeneousMatrix &bMc, double uMin, double uMax, double vMin,
                 double vMax, double rStar, double dt);
  //! Throws vpException naming the first bad field (the task's, the estimator's, or the coupling's).
  void validate() const;
  //! The estimator's configuration as vpServoNMPCTracking uses it: \e estimator with the task's dt, cam, p_BC, R_BC.
  vpTargetMotionEstimatorConfig estimatorConfig() const;
};

/*!
  \class vpServoNMPCTracking
  \ingroup group_nmpc
  \brief Model predictive spherical IBVS after a moving target: a vpTargetMotionEstimator filters the detections and
  predicts the target over the horizon, a vpServoNMPC plans from the filtered target. A loop calls it once per frame
  with the detection, or without one, and the measured vehicle velocity \f$ v_W \f$ and attitude \f$ q_{WB} \f$.

  Per call (see \ref design "doc/design.md", "Tracking a moving target"):
  - the estimator is propagated with \f$ v_W, q_{WB} \f$ and updated with the detection at the time it was taken
    (\e latencySteps control periods ago: the camera pipeline's delay);
  - before the first detection, and while the estimate is not trustworthy
    (vpTargetMotionEstimator::isTrustworthy()), the task's own outage behaviour
    (vpServoNMPC::computeControlLawWithoutMeasurement()): hover before any measurement, else propagate;
  - otherwise the horizon takes the estimator's per-stage prediction of the target
    (vpServoNMPC::setTargetPrediction()) once the target-velocity std is at most
    vpServoNMPCTrackingConfig::maxPredictionVelocityStd, a target at rest before, and the task plans from the
    filtered relative position brought to the present, seen with the current attitude;
  - a frame without detection is an outage step of the task (vpServoNMPC::computeControlLawFromPrediction()): after
    vpServoNMPCConfig::outageTimeout without a detection, the safe hover.

  \code
  vpServoNMPCTrackingConfig cfg;                          // the measured defaults
  cfg.buildFrom(cam, bMc, uMin, uMax, vMin, vMax, 2.0, 0.05); // camera, bound, r* = 2 m, 20 Hz
  cfg.estimator.pixelNoise = 0.5;                         // the detector's noise
  vpServoNMPCTracking tracking(cfg);
  for (;;) {                                              // one control period
    vpColVector u = detected ? tracking.computeControlLaw(s, v_W, q_WB)  // s: vpFeatureSphereSO3 with its range
                             : tracking.computeControlLawWithoutMeasurement(v_W, q_WB);
    // u = [c, wx, wy, wz]: thrust (m/s^2) and body rates (rad/s)
  }
  \endcode
*/
class VISPNMPC_EXPORT vpServoNMPCTracking
{
public:
  //! Tracking with the default configuration.
  vpServoNMPCTracking();
  //! Tracking with \e cfg; throws vpException if \e cfg is invalid.
  explicit vpServoNMPCTracking(const vpServoNMPCTrackingConfig &cfg);

  //! Replace the configuration (validated first); the estimate and the plan are kept unless the horizon changes.
  void setConfig(const vpServoNMPCTrackingConfig &cfg);
  //! Current configuration (the estimator's camera and step are the task's).
  const vpServoNMPCTrackingConfig &getConfig() const { return m_cfg; }

  /*!
    One control period with a detection: feature \e s with its range s.getRange() (m), measured \e latencySteps
    periods ago (at most vpTargetMotionEstimatorConfig::maxLatencySteps), vehicle velocity \e v_W (3, world, m/s)
    and attitude \e q_WB now. Returns \f$ [c, \omega_x, \omega_y, \omega_z] \f$.
    Throws vpException (nothing changed) on a non-finite or invalid input.
  */
  vpColVector computeControlLaw(const vpFeatureSphereSO3 &s, const vpColVector &v_W, const vpQuaternionVector &q_WB,
                                unsigned int latencySteps = 0);
  //! As above from a bearing \e n_C (3, camera frame, \f$ n_z > 0 \f$) and a range \e r (m).
  vpColVector computeControlLawFromBearing(const vpColVector &n_C, double r, const vpColVector &v_W,
                                           const vpQuaternionVector &q_WB, unsigned int latencySteps = 0);
  //! One control period without a detection (see the class description).
  vpColVector computeControlLawWithoutMeasurement(const vpColVector &v_W, const vpQuaternionVector &q_WB);

  /*!
    The target's velocity is known (3, world, m/s; e.g. broadcast by the target): from the next call the horizon
    holds it constant instead of the estimator's prediction, until resetTargetVelocity().
  */
  void setTargetVelocity(const vpColVector &v_T_W);
  //! Back to the estimator's prediction.
  void resetTargetVelocity();

  //! Forget the estimate, the plan and the outage state.
  void reset();

  //! The task (plan, summary, configuration).
  const vpServoNMPC &getTask() const { return m_task; }
  //! The estimator (relative position, target velocity, covariance, mode probabilities).
  const vpTargetMotionEstimator &getEstimator() const { return m_estimator; }
  //! Summary of the task's last call.
  const vpServoNMPCSummary &getLastSolveSummary() const { return m_task.getLastSolveSummary(); }
  //! True when this frame had a detection and the task solved (no fallback to the previous plan, no hover, no
  //! tilt guard).
  bool lastSolveOk() const { return m_ok; }
  //! True when the last call planned with the estimator's prediction of the target (the velocity gate was open).
  bool isPredictionUsed() const { return m_predictionUsed; }
  //! The standoff \f$ r_s \f$ of the last plan [m] (vpServoNMPCTrackingConfig::standoffConfidence): the length of the
  //! task's desired relative position; \f$ |p^*| \f$ before the first plan from an estimate.
  double getStandoff() const;

private:
  vpColVector command(bool measured, const vpColVector &v_W, const vpQuaternionVector &q_WB);
  vpColVector plan(bool measured, const vpColVector &v_W, const vpQuaternionVector &q_WB);
  void applyStandoff();

  vpServoNMPCTrackingConfig m_cfg;
  vpServoNMPC m_task;
  vpTargetMotionEstimator m_estimator;
  vpColVector m_knownTargetVelocity = vpColVector(3, 0.0);
  bool m_targetVelocityKnown = false;
  bool m_ok = false;
  bool m_predictionUsed = false;
  //! p* lengthened to the standoff, handed to the task when the standoff changes (no allocation per period)
  vpColVector m_standoffReference = vpColVector(3, 0.0);
};

#endif
