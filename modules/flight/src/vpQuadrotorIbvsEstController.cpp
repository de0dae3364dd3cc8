/*
 * ViSP-NMPC: the classical IBVS baseline fed the NMPC's target-motion estimate. GPL-2.0-or-later.
 */
#include <visp3/flight/vpQuadrotorIbvsEstController.h>

#include "vpControllerEstimator.h"

#include <cmath>

#include <visp3/core/vpException.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/quadrotor/vpOptionCheck.h>

namespace {
const char *const kOwner = "vpQuadrotorIbvsEstOptions";

bool finite3(const vpColVector &v)
{
  return v.size() == 3 && std::isfinite(v.sumSquare());
}
} // namespace

void vpQuadrotorIbvsEstOptions::validate() const
{
  const double M = 1e6;
  vpCheckOptionValue(kOwner, "lambdaZero", "ibvs_est_lambda0", lambdaZero, 0, M, true);
  vpCheckOptionValue(kOwner, "lambdaInfinity", "ibvs_est_lambda_inf", lambdaInfinity, 0, M, true);
  vpCheckOptionValue(kOwner, "lambdaSlope", "ibvs_est_lambda_slope", lambdaSlope, 0, M, true);
  vpCheckOptionValue(kOwner, "velocityGain", "ibvs_est_kv", velocityGain, 0, M, true);
  vpCheckOptionValue(kOwner, "maxTilt", "ibvs_est_max_tilt_deg", maxTilt, 0, 80.0 * (M_PI / 180.0), true);
  vpCheckOptionValue(kOwner, "maxSpeed", "ibvs_est_max_speed", maxSpeed, 0, 100, true);
  vpCheckOptionValue(kOwner, "holdTimeout", "ibvs_est_hold", holdTimeout, 0, 100);
  vpCheckOptionValue(kOwner, "maxVelocityStd", "ibvs_est_max_vstd", maxVelocityStd, 0, 100, true);
}

vpQuadrotorIbvsGains vpQuadrotorIbvsEstOptions::ibvsGains(const vpQuadrotorScenario &sc) const
{
  validate();
  vpQuadrotorIbvsGains g = sc.ibvsGains(vpQuadrotorIbvsGains());
  g.lambdaZero = lambdaZero;
  g.lambdaInfinity = lambdaInfinity;
  g.lambdaSlope = lambdaSlope;
  g.velocityGain = velocityGain;
  g.maxTilt = maxTilt;
  g.maxSpeed = maxSpeed;
  g.holdTimeout = holdTimeout;
  g.compensateTargetMotion = false; // the estimate replaces the differentiated error
  g.useTargetVelocity = true;       // ... through the target-velocity feed-forward of the velocity loop
  g.validate();
  return g;
}

vpQuadrotorIbvsEstController::vpQuadrotorIbvsEstController(const vpQuadrotorScenario &sc,
                                                           const vpQuadrotorIbvsEstOptions &options)
    : vpQuadrotorIbvsEstController(sc, options, vpQuadrotorNMPCController::makeEstimatorConfig(sc))
{
}

vpQuadrotorIbvsEstController::vpQuadrotorIbvsEstController(const vpQuadrotorScenario &sc,
                                                           const vpQuadrotorIbvsEstOptions &options,
                                                           const vpTargetMotionEstimatorConfig &estimator)
    : m_options(options), m_ibvs(sc.makeCamera().get_bMc(), sc.rStar(), options.ibvsGains(sc)), m_estimator(estimator),
      m_latencySteps(sc.options().camera.latencySteps), m_dt(sc.dt()), m_feedForward(3, 0.0)
{
  vpCheckEstimatorLatency("vpQuadrotorIbvsEstController", m_latencySteps, estimator.maxLatencySteps);
}

void vpQuadrotorIbvsEstController::reset()
{
  m_ibvs.reset();
  m_estimator.reset();
  m_feedForward = 0.0;
}

vpColVector vpQuadrotorIbvsEstController::computeCommand(const vpQuadrotorObservation &obs, double t)
{
  const vpQuaternionVector q = vpCheckedAttitude("vpQuadrotorIbvsEstController", obs, t);
  // The time, velocity and attitude are the IBVS's checks too: past them, neither throws.
  vpFuseObservation(m_estimator, obs, q, m_latencySteps);
  const vpTargetMotionEstimator &est = m_estimator;

  vpQuadrotorObservation o = obs;
  o.targetVelocityKnown = true; // always: the IBVS's own drift term stays off
  o.targetVelocity_W = vpColVector(3, 0.0);
  if (est.isInitialised() && est.isTrustworthy() && est.getVelocityStd() <= m_options.maxVelocityStd &&
      est.getStepsSinceUpdate() * m_dt <= m_options.holdTimeout) {
    const vpColVector vT = est.getTargetVelocity();
    if (finite3(vT))
      o.targetVelocity_W = vT;
  }
  const vpColVector u = m_ibvs.computeCommand(o, t);
  m_feedForward = o.targetVelocity_W;
  return u;
}
