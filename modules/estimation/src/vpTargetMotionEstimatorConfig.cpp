#include <visp3/estimation/vpTargetMotionEstimatorConfig.h>

#include <cmath>
#include <string>

#include <visp3/core/vpException.h>

namespace {
void fail(const std::string &field, const std::string &what)
{
  throw vpException(vpException::badValue, "vpTargetMotionEstimatorConfig: " + field + " " + what);
}

void requireNonNegative(const std::string &field, double v)
{
  if (!std::isfinite(v) || v < 0.0)
    fail(field, "must be finite and >= 0");
}

//! \p why, when given, completes the message of a failure.
void requirePositive(const std::string &field, double v, const std::string &why = "")
{
  if (!std::isfinite(v) || !(v > 0.0))
    fail(field, "must be finite and > 0" + why);
}
} // namespace

void vpTargetMotionEstimatorConfig::validate() const
{
  requirePositive("dt", dt);
  requirePositive("tau", tau);
  requireNonNegative("sigmaAcceleration", sigmaAcceleration);
  requireNonNegative("sigmaAccelerationQuiet", sigmaAccelerationQuiet);
  requireNonNegative("sigmaDriftRest", sigmaDriftRest);
  requireNonNegative("restEntryRate", restEntryRate);
  if (motionModel != MOTION_SINGER_ACCELERATION && motionModel != MOTION_SINGER_JERK &&
      motionModel != MOTION_MANOEUVRE_JERK && motionModel != MOTION_MANOEUVRE_HARMONIC)
    fail("motionModel", "must be one of the vpMotionModel enumerators");
  if (motionModel == MOTION_MANOEUVRE_HARMONIC) {
    if (manoeuvreFrequencies.empty() || manoeuvreFrequencies.size() > static_cast<size_t>(kMaxManoeuvreFrequencies))
      fail("manoeuvreFrequencies", "must have 1 to " + std::to_string(kMaxManoeuvreFrequencies) + " entries");
    if (!interactingModels && manoeuvreFrequencies.size() != 1)
      fail("manoeuvreFrequencies", "must have exactly one entry when interactingModels is false (one model)");
    for (double w : manoeuvreFrequencies)
      if (!std::isfinite(w) || w < 0.0 || w > 100.0)
        fail("manoeuvreFrequencies", "entries must be finite and in [0, 100] rad/s");
    if (adaptiveFrequency)
      for (double w : manoeuvreFrequencies)
        if (!(w > 0.0))
          fail("manoeuvreFrequencies", "entries must be > 0 with adaptiveFrequency (the bank keeps their ratios)");
  }
  if (!std::isfinite(frequencyWindow) || !(frequencyWindow > 0.0) || frequencyWindow > 600.0)
    fail("frequencyWindow", "must be finite and in (0, 600] s");
  if (frequencyWindow / dt > 100000.0)
    fail("frequencyWindow", "must span at most 100000 steps of dt");
  if (!std::isfinite(minPeriodicFraction) || minPeriodicFraction < 0.0 || minPeriodicFraction > 1.0)
    fail("minPeriodicFraction", "must be finite and in [0, 1]");
  requireNonNegative("sigmaJerkPeriodic", sigmaJerkPeriodic);
  if (!std::isfinite(minManoeuvreFrequency) || !(minManoeuvreFrequency > 0.0) || minManoeuvreFrequency > 100.0)
    fail("minManoeuvreFrequency", "must be finite and in (0, 100] rad/s");
  if (!std::isfinite(maxManoeuvreFrequency) || maxManoeuvreFrequency < minManoeuvreFrequency ||
      maxManoeuvreFrequency > 100.0)
    fail("maxManoeuvreFrequency", "must be finite and in [minManoeuvreFrequency, 100] rad/s");
  requireNonNegative("sigmaJerk", sigmaJerk);
  requireNonNegative("sigmaJerkQuiet", sigmaJerkQuiet);
  requireNonNegative("sigmaJerkHarmonic", sigmaJerkHarmonic);
  requireNonNegative("initialJerkStd", initialJerkStd);
  requireNonNegative("modeSwitchRate", modeSwitchRate);
  requirePositive("pixelNoise", pixelNoise, " (it keeps the measurement covariance positive definite)");
  requirePositive("rangeNoise", rangeNoise, " (it keeps the measurement covariance positive definite)");
  requireNonNegative("velocityNoise", velocityNoise);
  if (!std::isfinite(cam.get_px()) || !(cam.get_px() > 0.0) || !std::isfinite(cam.get_py()) || !(cam.get_py() > 0.0) ||
      !std::isfinite(cam.get_u0()) || !std::isfinite(cam.get_v0()))
    fail("cam", "must have finite intrinsics with px, py > 0");
  if (p_BC.size() != 3 || !std::isfinite(p_BC[0]) || !std::isfinite(p_BC[1]) || !std::isfinite(p_BC[2]))
    fail("p_BC", "must be a finite 3-vector");
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      if (!std::isfinite(R_BC[i][j]))
        fail("R_BC", "must be finite");
  // Orthonormal with determinant +1 (to 1e-6).
  for (unsigned int i = 0; i < 3; ++i) {
    for (unsigned int j = 0; j < 3; ++j) {
      double d = 0.0;
      for (unsigned int k = 0; k < 3; ++k)
        d += R_BC[k][i] * R_BC[k][j];
      if (std::fabs(d - (i == j ? 1.0 : 0.0)) > 1e-6)
        fail("R_BC", "must be a rotation matrix (orthonormal)");
    }
  }
  const double det = R_BC[0][0] * (R_BC[1][1] * R_BC[2][2] - R_BC[1][2] * R_BC[2][1]) -
                     R_BC[0][1] * (R_BC[1][0] * R_BC[2][2] - R_BC[1][2] * R_BC[2][0]) +
                     R_BC[0][2] * (R_BC[1][0] * R_BC[2][1] - R_BC[1][1] * R_BC[2][0]);
  if (std::fabs(det - 1.0) > 1e-6)
    fail("R_BC", "must be a rotation matrix (determinant +1)");
  requireNonNegative("initialVelocityStd", initialVelocityStd);
  requireNonNegative("initialAccelerationStd", initialAccelerationStd);
  if (maxLatencySteps > 10000)
    fail("maxLatencySteps", "must be <= 10000");
  if (std::isnan(gateThreshold) || !(gateThreshold > 0.0))
    fail("gateThreshold", "must be > 0 (+inf disables the gate)");
  if (std::isnan(maxPositionStd) || !(maxPositionStd > 0.0))
    fail("maxPositionStd", "must be > 0");
  requireNonNegative("maxRelativePositionStd", maxRelativePositionStd);
}
