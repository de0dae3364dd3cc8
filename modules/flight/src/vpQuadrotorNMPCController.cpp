/*
 * ViSP-NMPC: vpServoNMPC behind the simulator's controller interface. GPL-2.0-or-later.
 */
#include <visp3/flight/vpQuadrotorNMPCController.h>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpException.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/quadrotor/vpQuadrotorParameters.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>

vpServoNMPCConfig vpQuadrotorNMPCController::makeConfig(const vpQuadrotorScenario &sc, const vpQuadrotorNMPCOptions &o)
{
  sc.validate();
  o.validate(sc.rStar());
  const vpCameraSensorModelOptions &c = sc.options().camera;
  const vpQuadrotorSimulationOptions &s = sc.options().simulation;
  vpServoNMPCConfig cfg;
  cfg.dt = sc.dt();
  cfg.horizon = o.horizon;
  // Camera, centred bound, extrinsics and p* = (r* + p_BC,x, 0, 0): the same for every program.
  const double u0 = c.principalU(), v0 = c.principalV();
  cfg.buildFrom(sc.cameraParameters(), sc.makeCamera().get_bMc(), u0 - 0.5 * c.boundWidth, u0 + 0.5 * c.boundWidth,
                v0 - 0.5 * c.boundHeight, v0 + 0.5 * c.boundHeight, s.rStar);
  cfg.tcMin = o.tcMin;
  cfg.distanceMin = o.rMin;
  cfg.rateXYMax = s.rateXYMax;
  cfg.rateZMax = s.rateZMax;
  cfg.thrustMax = s.thrustMax;
  cfg.maxIterations = o.maxIterations;
  // The vehicle's body-rate loop (PID gain K_p, motor lag tau_m) reaches a commanded rate after a first-order
  // equivalent lag of 1 / K_p (roll/pitch gain): the plan starts from the state that lag ahead.
  cfg.actuationDelay = o.actuationDelay ? *o.actuationDelay : std::min(cfg.dt, 1.0 / sc.vehicleParameters().rateKp[1]);
  // Offset-free: the plan carries the estimated unmodelled acceleration (a truth vehicle heavier, weaker or draggier
  // than the nominal model would otherwise leave a steady offset and lag a moving target).
  cfg.disturbanceTimeConstant = o.disturbanceTimeConstant;
  if (o.visibilityWeight)
    cfg.weightVisibility = *o.visibilityWeight;
  cfg.constraint = o.constraint;
  cfg.visibility = o.visibility;
  // The prediction model uses the nominal vehicle's linear drag (an identified vehicle constant, the same whatever
  // the scenario; model-mismatch studies perturb the truth vehicle, not this): without it the plan lags a fast
  // target by the drag it does not expect (moving scenario: mean range error 0.23 -> 0.11 m).
  cfg.drag = vpQuadrotorParameters().dragCoefficients;
  cfg.shooting = o.shooting;
  cfg.solver = o.solver;
  return cfg;
}

vpQuadrotorNMPCController::vpQuadrotorNMPCController(const vpQuadrotorScenario &sc, const vpQuadrotorNMPCOptions &o,
                                                     const vpQuadrotorTargetEstimatorOptions &e)
    : vpQuadrotorNMPCController(sc, makeConfig(sc, o), o, e)
{
}

vpTargetMotionEstimatorConfig vpQuadrotorNMPCController::makeEstimatorConfig(const vpQuadrotorScenario &sc,
                                                                             const vpQuadrotorTargetEstimatorOptions &o)
{
  o.validate();
  const vpCameraSensorModelOptions &c = sc.options().camera;
  vpTargetMotionEstimatorConfig e;
  e.dt = sc.dt();
  e.tau = o.tau;
  e.sigmaAcceleration = o.sigmaAcceleration;
  e.sigmaAccelerationQuiet = o.sigmaAccelerationQuiet;
  e.pixelNoise = std::max(c.pixelNoise, kPixelNoiseFloor);
  e.rangeNoise = std::max(c.rangeNoise, kRangeNoiseFloor);
  e.velocityNoise = std::max(sc.options().simulation.velocityNoise, e.velocityNoise);
  e.cam = sc.cameraParameters();
  const vpHomogeneousMatrix bMc = sc.makeCamera().get_bMc();
  e.p_BC = vpColVector(bMc.getTranslationVector());
  e.R_BC = bMc.getRotationMatrix();
  // A quiet acceleration model and harmonic-acceleration models (default): the horizon's prediction then carries the
  // turn of a reversing (gate) or weaving (S path) target; a Singer jerk model extrapolates the jerk and
  // misses the reversal a second ahead (doc/target_estimation.md, "Harmonic models").
  e.motionModel = o.motionModel;
  e.sigmaJerkHarmonic = o.sigmaJerkHarmonic;
  // One harmonic model that follows the target's frequency (default): a bank of fixed frequencies mixes the
  // predictions of models that bracket the frequency and predicts a reversal worse than one model on it
  // (doc/target_estimation.md, "Adaptive frequency").
  if (o.adaptiveFrequency) {
    e.adaptiveFrequency = true;
    e.manoeuvreFrequencies = {1.0};
    e.frequencyTimeConstant = o.frequencyTimeConstant;
  }
  // A rest model (default): a target at rest is averaged over seconds instead of being taken for a slow oscillation
  // by the harmonic models (doc/target_estimation.md, "Rest model").
  e.restModel = o.restModel;
  e.sigmaDriftRest = o.sigmaDriftRest;
  e.restEntryRate = o.restEntryRate;
  e.maxLatencySteps = std::max(e.maxLatencySteps, c.latencySteps + 1);
  return e;
}

vpQuadrotorNMPCController::vpQuadrotorNMPCController(const vpQuadrotorScenario &sc, const vpServoNMPCConfig &cfg,
                                                     const vpQuadrotorNMPCOptions &o,
                                                     const vpQuadrotorTargetEstimatorOptions &e)
    : m_task(cfg), m_estimator(makeEstimatorConfig(sc, e)),
      m_useEstimator(o.targetModel == vpQuadrotorNMPCOptions::TARGET_MODEL_ESTIMATOR), m_p_BC(m_task.getConfig().p_BC),
      m_R_BC(m_task.getConfig().R_BC), m_estimateTargetVelocity(o.motionCompensation), m_pPrev(3, 0.0), m_vT_W(3, 0.0),
      m_latencySteps(sc.options().camera.latencySteps), m_dt(sc.dt()),
      m_maxPredictionVelocityStd(e.maxPredictionVelocityStd)
{
  o.validate(sc.rStar());
}

void vpQuadrotorNMPCController::reset()
{
  m_task.reset();
  m_task.resetTargetVelocity();
  m_estimator.reset();
  m_havePrev = false;
  m_sinceMeasurement = 0.0;
  m_vT_W = 0.0;
  m_history.clear();
  m_ok = false;
}

void vpQuadrotorNMPCController::updateTargetVelocity(const vpQuadrotorObservation &obs)
{
  // p = R_WB (R_BC n r + p_BC): body-to-target vector in world-aligned axes; v_T = v_W + dp/dt.
  const vpRotationMatrix R_WB(obs.q_WB);
  const vpColVector p =
      static_cast<vpMatrix>(R_WB) * (static_cast<vpMatrix>(m_R_BC) * obs.bearing * obs.range + m_p_BC);
  if (m_havePrev && obs.time > m_tPrev) {
    const double h = obs.time - m_tPrev;
    const vpColVector vRaw = obs.v_W + (p - m_pPrev) / h;
    const double alpha = h / (kTau + h); // first-order low pass, exact for a constant target velocity
    m_vT_W = m_vT_W + alpha * (vRaw - m_vT_W);
  }
  m_pPrev = p;
  m_tPrev = obs.time;
  m_havePrev = true;
}

void vpQuadrotorNMPCController::compensateLatency(const vpQuadrotorObservation &obs, vpColVector &n_C, double &r) const
{
  if (m_latencySteps == 0 || m_history.size() < m_latencySteps + 1)
    return; // nothing to do, or not enough history yet (first steps): use the measurement as it is
  const vpMatrix R_BC = static_cast<vpMatrix>(m_R_BC);
  vpColVector p = static_cast<vpMatrix>(m_history.front().second) * (R_BC * n_C * r + m_p_BC);
  const vpColVector vT = obs.targetVelocityKnown ? obs.targetVelocity_W : m_vT_W;
  for (size_t j = 0; j + 1 < m_history.size(); ++j)
    p += (vT - m_history[j].first) * m_dt;
  const vpColVector c_p = R_BC.t() * (static_cast<vpMatrix>(m_history.back().second).t() * p - m_p_BC);
  const double rNow = c_p.frobeniusNorm();
  if (std::isfinite(rNow) && rNow > 1e-6) {
    n_C = c_p / rNow;
    r = rNow;
  }
}

vpColVector vpQuadrotorNMPCController::getTargetVelocityEstimate() const
{
  return (m_useEstimator && m_estimator.isInitialised()) ? m_estimator.getTargetVelocity() : m_vT_W;
}

vpColVector vpQuadrotorNMPCController::computeCommand(const vpQuadrotorObservation &obs, double)
{
  m_ok = false;
  if (obs.measurementValid) {
    vpFeatureSphereSO3 s;
    s.buildFrom(obs.bearing, obs.range); // validates the measurement before anything is stored
  }
  // Reject a bad vehicle state before it enters the history (the task itself checks it again).
  bool finite = obs.v_W.size() == 3 && obs.q_WB.size() == 4;
  for (unsigned int i = 0; finite && i < 3; ++i)
    finite = std::isfinite(obs.v_W[i]);
  for (unsigned int i = 0; finite && i < 4; ++i)
    finite = std::isfinite(obs.q_WB[i]);
  const double qNorm = finite ? std::sqrt(obs.q_WB.sumSquare()) : 0.0;
  if (!finite || std::fabs(qNorm - 1.0) > 1e-3)
    throw vpException(vpException::badValue, "vpQuadrotorNMPCController: non-finite velocity or non-unit attitude");
  if (obs.measurementValid && !(obs.bearing[2] > 1e-6))
    throw vpException(vpException::badValue, "vpQuadrotorNMPCController: a measured bearing must point in front of the "
                                             "camera (n_z > 0)");
  const vpColVector u = m_useEstimator ? commandEstimator(obs) : commandLowPass(obs);
  const vpServoNMPCSummary::vpStatus st = m_task.getLastSolveStatus();
  m_ok = obs.measurementValid && st != vpServoNMPCSummary::STATUS_FALLBACK && st != vpServoNMPCSummary::STATUS_HOVER &&
         st != vpServoNMPCSummary::STATUS_TILT_GUARD;
  return u;
}

vpColVector vpQuadrotorNMPCController::commandEstimator(const vpQuadrotorObservation &obs)
{
  m_estimator.propagate(obs.v_W, obs.q_WB);
  if (obs.measurementValid)
    m_estimator.update(obs.bearing, obs.range, m_latencySteps);
  m_sinceMeasurement = obs.measurementValid ? 0.0 : m_sinceMeasurement + m_dt;
  // An outage longer than the task's timeout ends in the safe hover whatever the estimator says: its prediction has
  // no measurement left to hold it, and a vehicle chasing a predicted target can run after its own motion (the
  // trust threshold grows with the predicted range).
  if (m_estimator.isInitialised() && m_sinceMeasurement > m_task.getConfig().outageTimeout + 1e-9)
    return m_task.computeSafeHover(obs.v_W, obs.q_WB);
  if (!m_estimator.isInitialised() || !m_estimator.isTrustworthy())
    return m_task.computeControlLawWithoutMeasurement(obs.v_W, obs.q_WB); // the task's outage behaviour (hover before any measurement)
  if (obs.targetVelocityKnown)
    m_task.setTargetVelocity(obs.targetVelocity_W);
  else if (!m_estimateTargetVelocity)
    m_task.resetTargetVelocity(); // static-target assumption (the estimator still filters the position)
  else if (m_estimator.getVelocityStd() > m_maxPredictionVelocityStd)
    m_task.resetTargetVelocity(); // a prediction from a velocity this uncertain would be chased (first second, outages)
  else
    m_task.setTargetPrediction(m_estimator.predictTargetMotion(m_task.getConfig().horizon, m_task.getConfig().dt));
  // The filtered relative position, now, as the camera sees it with the current attitude.
  const vpColVector p = m_estimator.getRelativePosition();
  const vpMatrix R_WB = static_cast<vpMatrix>(vpRotationMatrix(obs.q_WB));
  const vpColVector c_p = static_cast<vpMatrix>(m_R_BC).t() * (R_WB.t() * p - m_p_BC);
  const double r = c_p.frobeniusNorm();
  if (!(r > 1e-6))
    return m_task.computeControlLawWithoutMeasurement(obs.v_W, obs.q_WB);
  return m_task.computeControlLawFromBearing(c_p / r, r, obs.v_W, obs.q_WB);
}

vpColVector vpQuadrotorNMPCController::commandLowPass(const vpQuadrotorObservation &obs)
{
  vpColVector u;
  m_history.emplace_back(obs.v_W, vpRotationMatrix(obs.q_WB));
  while (m_history.size() > m_latencySteps + 1)
    m_history.pop_front();
  if (obs.measurementValid) {
    if (obs.targetVelocityKnown) {
      m_task.setTargetVelocity(obs.targetVelocity_W);
    } else if (m_estimateTargetVelocity) {
      updateTargetVelocity(obs);
      m_task.setTargetVelocity(m_vT_W);
    }
    vpColVector n_C = obs.bearing;
    double r = obs.range;
    compensateLatency(obs, n_C, r);
    vpFeatureSphereSO3 s;
    s.buildFrom(n_C, r);
    u = m_task.computeControlLaw(s, obs.v_W, obs.q_WB);
  } else {
    u = m_task.computeControlLawWithoutMeasurement(obs.v_W, obs.q_WB);
  }
  return u;
}
