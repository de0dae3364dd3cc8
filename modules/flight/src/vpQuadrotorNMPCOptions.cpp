/*
 * ViSP-NMPC: validation of the NMPC adapter's and its estimator's options. GPL-2.0-or-later.
 */
#include <visp3/flight/vpQuadrotorNMPCOptions.h>

#include <visp3/core/vpException.h>
#include <visp3/quadrotor/vpOptionCheck.h>

void vpQuadrotorNMPCOptions::validate(double rStar) const
{
  const char *o = "vpQuadrotorNMPCOptions";
  const double m = 1e6;
  vpCheckOptionValue(o, "tcMin", "tc_min", tcMin, 0, m, true);
  vpCheckOptionValue(o, "horizon", "nmpc_horizon", horizon, 1, 500);
  vpCheckOptionValue(o, "maxIterations", "nmpc_max_iterations", maxIterations, 1, 1000);
  if (visibilityWeight)
    vpCheckOptionValue(o, "visibilityWeight", "nmpc_visibility_weight", *visibilityWeight, 0, m);
  if (actuationDelay)
    vpCheckOptionValue(o, "actuationDelay", "nmpc_actuation_delay", *actuationDelay, 0, 1);
  vpCheckOptionValue(o, "disturbanceTimeConstant", "nmpc_disturbance_tau", disturbanceTimeConstant, 0, 100);
  vpCheckOptionValue(o, "rMin", "r_min", rMin, 0, m);
  if (constraint != vpServoNMPCConfig::CONSTRAINT_NONE && constraint != vpServoNMPCConfig::CONSTRAINT_TTC &&
      constraint != vpServoNMPCConfig::CONSTRAINT_DISTANCE)
    throw vpException(vpException::badValue, "bad value %d for vpQuadrotorNMPCOptions::constraint", constraint);
  if (visibility != vpServoNMPCConfig::VISIBILITY_OFF && visibility != vpServoNMPCConfig::VISIBILITY_ACTUAL &&
      visibility != vpServoNMPCConfig::VISIBILITY_VIRTUAL)
    throw vpException(vpException::badValue, "bad value %d for vpQuadrotorNMPCOptions::visibility", visibility);
  if (shooting != vpServoNMPCConfig::SHOOTING_SINGLE && shooting != vpServoNMPCConfig::SHOOTING_MULTIPLE)
    throw vpException(vpException::badValue, "bad value %d for vpQuadrotorNMPCOptions::shooting", shooting);
  if (solver != vpServoNMPCConfig::SOLVER_STRUCTURED && solver != vpServoNMPCConfig::SOLVER_CERES)
    throw vpException(vpException::badValue, "bad value %d for vpQuadrotorNMPCOptions::solver", solver);
  if (targetModel != TARGET_MODEL_ESTIMATOR && targetModel != TARGET_MODEL_LOWPASS)
    throw vpException(vpException::badValue, "bad value %d for vpQuadrotorNMPCOptions::targetModel", targetModel);
  if (rStar > 0.0 && constraint == vpServoNMPCConfig::CONSTRAINT_DISTANCE && !(rMin < rStar))
    throw vpException(vpException::badValue,
                      "bad value %g for parameter 'r_min' (vpQuadrotorNMPCOptions::rMin: the safety distance must be "
                      "below r_star = %g)",
                      rMin, rStar);
}

void vpQuadrotorTargetEstimatorOptions::validate() const
{
  const char *o = "vpQuadrotorTargetEstimatorOptions";
  vpCheckOptionValue(o, "tau", "est_tau", tau, 0, 100, true);
  vpCheckOptionValue(o, "sigmaAcceleration", "est_sigma_a", sigmaAcceleration, 0, 100, true);
  vpCheckOptionValue(o, "sigmaAccelerationQuiet", "est_sigma_a_quiet", sigmaAccelerationQuiet, 0, 100);
  vpCheckOptionValue(o, "sigmaJerkHarmonic", "est_sigma_jh", sigmaJerkHarmonic, 0, 100);
  vpCheckOptionValue(o, "frequencyTimeConstant", "est_freq_tau", frequencyTimeConstant, 0, 100, true);
  vpCheckOptionValue(o, "maxPredictionVelocityStd", "est_max_vstd", maxPredictionVelocityStd, 0, 100, true);
  vpCheckOptionValue(o, "sigmaDriftRest", "est_sigma_rest", sigmaDriftRest, 0, 100);
  vpCheckOptionValue(o, "restEntryRate", "est_rest_entry", restEntryRate, 0, 100);
  if (motionModel != vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC &&
      motionModel != vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_JERK)
    throw vpException(vpException::badValue,
                      "bad value %d for vpQuadrotorTargetEstimatorOptions::motionModel (parameter 'est_model': "
                      "harmonic or jerk)",
                      motionModel);
}
