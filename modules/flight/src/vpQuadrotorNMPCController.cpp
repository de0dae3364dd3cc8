/*
 * ViSP-NMPC: vpServoNMPCTracking behind the simulator's controller interface. GPL-2.0-or-later.
 */
#include <visp3/flight/vpQuadrotorNMPCController.h>

#include "vpControllerEstimator.h"

#include <algorithm>
#include <cmath>

#include <visp3/core/vpException.h>
#include <visp3/quadrotor/vpQuadrotorParameters.h>

vpServoNMPCTrackingConfig vpQuadrotorNMPCController::makeConfig(const vpQuadrotorScenario &sc,
                                                                const vpServoNMPCTrackingConfig &user,
                                                                std::optional<double> actuationDelay)
{
  sc.validate();
  // The safety distance against the scenario's r* (buildFrom() below sets p* from it), named as the runner's
  // parameter: below r* for the distance constraint, and with the safety-distance row's margin while the row is on.
  const vpServoNMPCConfig &ut = user.task;
  const double rStar = sc.options().simulation.rStar;
  const bool row = ut.weightSafetyDistance > 0;
  if ((row || ut.constraint == vpServoNMPCConfig::CONSTRAINT_DISTANCE) &&
      !(ut.distanceMin + (row ? ut.safetyDistanceMargin : 0.0) < rStar))
    throw vpException(vpException::badValue,
                      "bad value %.17g for parameter 'r_min' (vpServoNMPCConfig::distanceMin: the safety distance, "
                      "plus the safety-distance margin %.17g while nmpc_safety_weight > 0, must be below r_star = "
                      "%.17g)",
                      ut.distanceMin, row ? ut.safetyDistanceMargin : 0.0, rStar);
  user.validate();
  if (actuationDelay && !(*actuationDelay >= 0.0 && *actuationDelay <= 1.0))
    throw vpException(vpException::badValue,
                      "bad value %.17g for parameter 'nmpc_actuation_delay' (the actuation delay, s): allowed [0, 1]",
                      *actuationDelay);
  const vpCameraSensorModelOptions &c = sc.options().camera;
  const vpQuadrotorSimulationOptions &s = sc.options().simulation;
  vpServoNMPCTrackingConfig cfg = user;
  // Camera, centred bound, extrinsics, p* = (r* + p_BC,x, 0, 0) and the control period: the simulated camera's.
  const double u0 = c.principalU(), v0 = c.principalV();
  cfg.buildFrom(sc.cameraParameters(), sc.makeCamera().get_bMc(), u0 - 0.5 * c.boundWidth, u0 + 0.5 * c.boundWidth,
                v0 - 0.5 * c.boundHeight, v0 + 0.5 * c.boundHeight, s.rStar, sc.dt());
  vpServoNMPCConfig &t = cfg.task;
  t.rateXYMax = s.rateXYMax;
  t.rateZMax = s.rateZMax;
  t.thrustMax = s.thrustMax;
  // The vehicle's body-rate loop (PID gain K_p, motor lag tau_m) reaches a commanded rate after a first-order
  // equivalent lag of 1 / K_p (roll/pitch gain): the plan starts from the state that lag ahead.
  t.actuationDelay = actuationDelay ? *actuationDelay : std::min(t.dt, 1.0 / sc.vehicleParameters().rateKp[1]);
  // The prediction model uses the nominal vehicle's linear drag (an identified vehicle constant, the same whatever
  // the scenario; model-mismatch studies perturb the truth vehicle, not this): without it the plan lags a fast
  // target by the drag it does not expect (moving scenario: mean range error 0.23 -> 0.11 m).
  t.drag = vpQuadrotorParameters().dragCoefficients;
  // The sensors: the noise the estimator assumes, and the latency it must hold.
  vpTargetMotionEstimatorConfig &e = cfg.estimator;
  e.pixelNoise = std::max(c.pixelNoise, kPixelNoiseFloor);
  e.rangeNoise = std::max(c.rangeNoise, kRangeNoiseFloor);
  e.velocityNoise = std::max(s.velocityNoise, e.velocityNoise);
  e.maxLatencySteps = std::max(e.maxLatencySteps, c.latencySteps + 1);
  cfg.validate();
  return cfg;
}

vpTargetMotionEstimatorConfig vpQuadrotorNMPCController::makeEstimatorConfig(const vpQuadrotorScenario &sc,
                                                                             const vpServoNMPCTrackingConfig &user,
                                                                             std::optional<double> actuationDelay)
{
  return makeConfig(sc, user, actuationDelay).estimatorConfig(); // validated by makeConfig()
}

vpQuadrotorNMPCController::vpQuadrotorNMPCController(const vpQuadrotorScenario &sc)
    : vpQuadrotorNMPCController(sc, makeConfig(sc))
{
}

vpQuadrotorNMPCController::vpQuadrotorNMPCController(const vpQuadrotorScenario &sc,
                                                     const vpServoNMPCTrackingConfig &cfg)
    : m_tracking(cfg), m_latencySteps(sc.options().camera.latencySteps)
{
  vpCheckEstimatorLatency("vpQuadrotorNMPCController", m_latencySteps, cfg.estimator.maxLatencySteps);
}

vpColVector vpQuadrotorNMPCController::computeCommand(const vpQuadrotorObservation &obs, double)
{
  if (obs.targetVelocityKnown)
    m_tracking.setTargetVelocity(obs.targetVelocity_W);
  else
    m_tracking.resetTargetVelocity();
  if (obs.measurementValid)
    return m_tracking.computeControlLawFromBearing(obs.bearing, obs.range, obs.v_W, obs.q_WB, m_latencySteps);
  return m_tracking.computeControlLawWithoutMeasurement(obs.v_W, obs.q_WB);
}
