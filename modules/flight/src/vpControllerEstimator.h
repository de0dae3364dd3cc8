/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*
  What the controllers with a target-motion estimator share (internal to visp_flight): the check of the scenario's
  latency, the check of each observation, and the estimator step of each observation.
*/
#ifndef VP_CONTROLLER_ESTIMATOR_H
#define VP_CONTROLLER_ESTIMATOR_H

#include <visp3/core/vpException.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/estimation/vpTargetMotionEstimator.h>
#include <visp3/quadrotor/vpQuadrotorObservation.h>

#include <cmath>

//! Throws vpException::badValue naming \e controller when \e latencySteps exceeds the estimator's \e maxLatencySteps.
inline void vpCheckEstimatorLatency(const char *controller, unsigned int latencySteps, unsigned int maxLatencySteps)
{
  if (latencySteps > maxLatencySteps)
    throw vpException(vpException::badValue,
                      "%s: the scenario's latency_steps = %u exceeds the estimator's maxLatencySteps = %u", controller,
                      latencySteps, maxLatencySteps);
}

/*!
  The unit attitude of \e obs; throws vpException::badValue naming \e controller unless the time \e t, the velocity
  (3) and the attitude (4, not zero) are finite.
*/
inline vpQuaternionVector vpCheckedAttitude(const char *controller, const vpQuadrotorObservation &obs, double t)
{
  const double qn = obs.q_WB.size() == 4 ? std::sqrt(obs.q_WB.sumSquare()) : 0.0;
  if (!std::isfinite(t) || obs.v_W.size() != 3 || !std::isfinite(obs.v_W.sumSquare()) || !std::isfinite(qn) ||
      qn < 1e-6)
    throw vpException(vpException::badValue, "%s: non-finite time, velocity or attitude", controller);
  return vpQuaternionVector(obs.q_WB.x() / qn, obs.q_WB.y() / qn, obs.q_WB.z() / qn, obs.q_WB.w() / qn);
}

/*!
  One estimator step of the observation \e obs: propagated with the measured velocity and the attitude \e q (unit),
  then updated with the bearing and range measured \e latencySteps ago when the observation carries a usable one
  (finite, in front of the camera, range in (0, 1e6] m).
*/
inline void vpFuseObservation(vpTargetMotionEstimator &estimator, const vpQuadrotorObservation &obs,
                              const vpQuaternionVector &q, unsigned int latencySteps)
{
  estimator.propagate(obs.v_W, q);
  if (obs.measurementValid && obs.bearing.size() == 3 && std::isfinite(obs.bearing.sumSquare()) &&
      obs.bearing[2] > 1e-6 * std::sqrt(obs.bearing.sumSquare()) && std::isfinite(obs.range) && obs.range > 0.0 &&
      obs.range <= 1e6)
    estimator.update(obs.bearing, obs.range, latencySteps);
}

#endif
