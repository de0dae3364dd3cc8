/*
 * vpServoNMPCTracking: the estimator and the task flying together after a moving target. GPL-2.0-or-later.
 */
#include <visp3/nmpc/vpServoNMPCTracking.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/vs/vpServoException.h>

#include <cmath>

namespace {
// The estimator sees the camera the task sees, at the task's rate.
vpServoNMPCTrackingConfig withTaskCamera(vpServoNMPCTrackingConfig c)
{
  c.estimator = c.estimatorConfig();
  return c;
}

// Validates the vehicle state and the measurement before anything is changed (the estimator is propagated first).
void checkInputs(const vpColVector *n_C, double r, const vpColVector &v_W, const vpQuaternionVector &q_WB)
{
  bool finite = v_W.size() == 3 && q_WB.size() == 4;
  for (unsigned int i = 0; finite && i < 3; ++i)
    finite = std::isfinite(v_W[i]);
  for (unsigned int i = 0; finite && i < 4; ++i)
    finite = std::isfinite(q_WB[i]);
  if (!finite || std::fabs(std::sqrt(q_WB.sumSquare()) - 1.0) > 1e-3)
    throw vpServoException(vpServoException::servoError,
                           "vpServoNMPCTracking: v_W must be 3 finite values and q_WB a unit quaternion");
  if (n_C == nullptr)
    return;
  vpFeatureSphereSO3 s;
  s.buildFrom(*n_C, r); // finite, non-zero bearing, range in range
  const double n = n_C->frobeniusNorm();
  if (!((*n_C)[2] > 1e-6 * n))
    throw vpServoException(vpServoException::servoError,
                           "vpServoNMPCTracking: a measured bearing must point in front of the camera (n_z > 0)");
}
} // namespace

void vpServoNMPCTrackingConfig::buildFrom(const vpCameraParameters &cam, const vpHomogeneousMatrix &bMc, double uMin,
                                          double uMax, double vMin, double vMax, double rStar, double dt)
{
  vpServoNMPCConfig t = task;
  t.dt = dt;
  t.buildFrom(cam, bMc, uMin, uMax, vMin, vMax, rStar); // validates
  task = t;
}

vpTargetMotionEstimatorConfig vpServoNMPCTrackingConfig::estimatorConfig() const
{
  vpTargetMotionEstimatorConfig e = estimator;
  e.dt = task.dt;
  e.cam = task.cam;
  e.p_BC = task.p_BC;
  e.R_BC = task.R_BC;
  return e;
}

void vpServoNMPCTrackingConfig::validate() const
{
  const vpServoNMPCTrackingConfig c = withTaskCamera(*this);
  c.task.validate();
  c.estimator.validate();
  if (!(maxPredictionVelocityStd > 0.0) || !std::isfinite(maxPredictionVelocityStd))
    throw vpException(vpException::badValue,
                      "vpServoNMPCTrackingConfig::maxPredictionVelocityStd must be finite and > 0, got %.17g",
                      maxPredictionVelocityStd);
  if (!(standoffConfidence >= 0.0) || !std::isfinite(standoffConfidence))
    throw vpException(vpException::badValue,
                      "vpServoNMPCTrackingConfig::standoffConfidence must be finite and >= 0, got %.17g",
                      standoffConfidence);
  if (!(standoffLookahead >= 0.0) || !(standoffLookahead <= 1e3))
    throw vpException(vpException::badValue,
                      "vpServoNMPCTrackingConfig::standoffLookahead must be in [0, 1e3] s, got %.17g",
                      standoffLookahead);
}

vpServoNMPCTracking::vpServoNMPCTracking() : vpServoNMPCTracking(vpServoNMPCTrackingConfig()) {}

vpServoNMPCTracking::vpServoNMPCTracking(const vpServoNMPCTrackingConfig &cfg)
    : m_cfg((cfg.validate(), withTaskCamera(cfg))), m_task(m_cfg.task), m_estimator(m_cfg.estimator)
{
}

void vpServoNMPCTracking::setConfig(const vpServoNMPCTrackingConfig &cfg)
{
  cfg.validate();
  const vpServoNMPCTrackingConfig c = withTaskCamera(cfg);
  m_task.setConfig(c.task);
  m_estimator.setConfig(c.estimator);
  m_cfg = c;
}

void vpServoNMPCTracking::setTargetVelocity(const vpColVector &v_T_W)
{
  bool ok = v_T_W.size() == 3;
  for (unsigned int i = 0; ok && i < 3; ++i)
    ok = std::isfinite(v_T_W[i]);
  if (!ok)
    throw vpServoException(vpServoException::servoError, "vpServoNMPCTracking: v_T_W must be 3 finite values");
  m_knownTargetVelocity = v_T_W;
  m_targetVelocityKnown = true;
}

void vpServoNMPCTracking::resetTargetVelocity()
{
  m_targetVelocityKnown = false;
}

void vpServoNMPCTracking::reset()
{
  m_task.reset();
  m_task.resetTargetVelocity();
  m_estimator.reset();
  m_ok = false;
  m_predictionUsed = false;
}

vpColVector vpServoNMPCTracking::computeControlLaw(const vpFeatureSphereSO3 &s, const vpColVector &v_W,
                                                   const vpQuaternionVector &q_WB, unsigned int latencySteps)
{
  return computeControlLawFromBearing(s.getBearing(), s.getRange(), v_W, q_WB, latencySteps);
}

vpColVector vpServoNMPCTracking::computeControlLawFromBearing(const vpColVector &n_C, double r, const vpColVector &v_W,
                                                              const vpQuaternionVector &q_WB, unsigned int latencySteps)
{
  checkInputs(&n_C, r, v_W, q_WB);
  if (latencySteps > m_cfg.estimator.maxLatencySteps)
    throw vpServoException(vpServoException::servoError,
                           "vpServoNMPCTracking: latencySteps = %u exceeds the estimator's maxLatencySteps = %u",
                           latencySteps, m_cfg.estimator.maxLatencySteps);
  m_estimator.propagate(v_W, q_WB);
  m_estimator.update(n_C, r, latencySteps);
  return command(true, v_W, q_WB);
}

vpColVector vpServoNMPCTracking::computeControlLawWithoutMeasurement(const vpColVector &v_W,
                                                                     const vpQuaternionVector &q_WB)
{
  checkInputs(nullptr, 0.0, v_W, q_WB);
  m_estimator.propagate(v_W, q_WB);
  return command(false, v_W, q_WB);
}

vpColVector vpServoNMPCTracking::command(bool measured, const vpColVector &v_W, const vpQuaternionVector &q_WB)
{
  m_ok = false;
  m_predictionUsed = false;
  const vpColVector u = plan(measured, v_W, q_WB);
  const vpServoNMPCSummary::vpStatus st = m_task.getLastSolveStatus();
  m_ok = measured && st != vpServoNMPCSummary::STATUS_FALLBACK && st != vpServoNMPCSummary::STATUS_HOVER &&
         st != vpServoNMPCSummary::STATUS_TILT_GUARD;
  return u;
}

vpColVector vpServoNMPCTracking::plan(bool measured, const vpColVector &v_W, const vpQuaternionVector &q_WB)
{
  if (!m_estimator.isInitialised() || !m_estimator.isTrustworthy())
    return m_task.computeControlLawWithoutMeasurement(v_W, q_WB); // hover before any measurement, else propagate
  applyStandoff();
  if (m_targetVelocityKnown) {
    m_task.setTargetVelocity(m_knownTargetVelocity);
  } else if (m_estimator.getVelocityStd() > m_cfg.maxPredictionVelocityStd) {
    m_task.resetTargetVelocity(); // a prediction from a velocity this uncertain would be chased
  } else {
    m_task.setTargetPrediction(m_estimator.predictTargetMotion(m_cfg.task.horizon, m_cfg.task.dt));
    m_predictionUsed = true;
  }
  // The filtered relative position, now, as the camera sees it with the current attitude.
  const vpMatrix R_WB = static_cast<vpMatrix>(vpRotationMatrix(q_WB));
  const vpColVector c_p =
      static_cast<vpMatrix>(m_cfg.task.R_BC).t() * (R_WB.t() * m_estimator.getRelativePosition() - m_cfg.task.p_BC);
  const double r = c_p.frobeniusNorm();
  if (!(r > 1e-6))
    return m_task.computeControlLawWithoutMeasurement(v_W, q_WB);
  return measured ? m_task.computeControlLawFromBearing(c_p / r, r, v_W, q_WB)
                  : m_task.computeControlLawFromPrediction(c_p / r, r, v_W, q_WB);
}

double vpServoNMPCTracking::getStandoff() const
{
  return m_task.getConfig().desiredRelativePosition.frobeniusNorm();
}

void vpServoNMPCTracking::applyStandoff()
{
  const vpColVector &p_star = m_cfg.task.desiredRelativePosition;
  const double r_star = p_star.frobeniusNorm();
  double sigmaPosition = 0.0, sigmaVelocity = 0.0;
  m_estimator.getLineOfSightStd(sigmaPosition, sigmaVelocity);
  const double margin = m_cfg.standoffConfidence * (sigmaPosition + m_cfg.standoffLookahead * sigmaVelocity);
  // kappa = 0 (0 * inf is NaN before initialisation), an infinite std or p* = 0: the standoff is |p*|.
  // Capped at kMaxStandoff: a large confidence factor on a far, uncertain target must not push p* past the task's
  // bound on it (1e6 m), which would make a valid configuration throw in the control loop.
  const double standoff =
      m_cfg.standoffConfidence > 0.0 && std::isfinite(margin) && r_star > 0.0
          ? std::max(r_star, std::min(m_cfg.task.distanceMin + margin, vpServoNMPCTrackingConfig::kMaxStandoff))
          : r_star;
  if (standoff == getStandoff())
    return;
  const double scale = standoff > r_star ? standoff / r_star : 1.0;
  for (unsigned int i = 0; i < 3; ++i)
    m_standoffReference[i] = scale * p_star[i];
  m_task.setDesiredRelativePosition(m_standoffReference);
}
