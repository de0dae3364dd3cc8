#include <visp3/nmpc/vpServoNMPCConfig.h>
#include <visp3/vs/vpServoException.h>

#include <visp3/core/vpMath.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace {
void fail(const std::string &what)
{
  throw vpServoException(vpServoException::servoError, "vpServoNMPCConfig: %s", what.c_str());
}
void checkNonNeg(double v, const char *name)
{
  if (!std::isfinite(v) || v < 0)
    fail(std::string(name) + " must be finite and >= 0");
}
void checkVec(const vpColVector &v, const char *name, bool nonNeg)
{
  if (v.size() != 3)
    fail(std::string(name) + " must have 3 elements");
  for (unsigned int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i]) || (nonNeg && v[i] < 0))
      fail(std::string(name) + (nonNeg ? " must be finite and >= 0" : " must be finite"));
}
} // namespace

void vpServoNMPCConfig::checkSafetyFloor(const vpColVector &p_star) const
{
  if (!(weightSafetyDistance > 0) || p_star.size() != 3 || p_BC.size() != 3)
    return;
  const double range =
      std::sqrt(vpMath::sqr(p_star[0] - p_BC[0]) + vpMath::sqr(p_star[1] - p_BC[1]) + vpMath::sqr(p_star[2] - p_BC[2]));
  const double floor = distanceMin + safetyDistanceMargin;
  if (!(range > floor)) {
    std::ostringstream os;
    os << "the desired camera range |p* - p_BC| = " << range
       << " m must exceed distanceMin + safetyDistanceMargin = " << floor
       << " m (the safety-distance row would hold the vehicle further back); lower distanceMin or set "
       << "weightSafetyDistance = 0";
    fail(os.str());
  }
}

void vpServoNMPCConfig::validate() const
{
  if (horizon == 0 || horizon > 500)
    fail("horizon must be in [1, 500]");
  if (!std::isfinite(dt) || dt <= 0 || dt > 1.0)
    fail("dt must be in (0, 1] s");
  const double fx = cam.get_px(), fy = cam.get_py();
  if (!std::isfinite(fx) || !std::isfinite(fy) || fx <= 0 || fy <= 0 || !std::isfinite(cam.get_u0()) ||
      !std::isfinite(cam.get_v0()))
    fail("camera intrinsics must be finite with px, py > 0");
  if (!std::isfinite(boundUMin) || !std::isfinite(boundUMax) || !std::isfinite(boundVMin) ||
      !std::isfinite(boundVMax) || boundUMin >= boundUMax || boundVMin >= boundVMax)
    fail("image bound must be finite and non-empty (uMin < uMax, vMin < vMax)");
  if (boundUMin >= cam.get_u0() || boundUMax <= cam.get_u0() || boundVMin >= cam.get_v0() || boundVMax <= cam.get_v0())
    fail("image bound must contain the principal point");
  checkVec(p_BC, "p_BC", false);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      if (!std::isfinite(R_BC[i][j]))
        fail("R_BC must be finite");
  if (!R_BC.isARotationMatrix(1e-6))
    fail("R_BC must be a rotation matrix");
  checkVec(weightPosition, "weightPosition", true);
  checkVec(weightVelocity, "weightVelocity", true);
  checkVec(weightRates, "weightRates", true);
  checkNonNeg(weightTilt, "weightTilt");
  checkNonNeg(weightPerception, "weightPerception");
  checkNonNeg(weightThrust, "weightThrust");
  checkNonNeg(weightVisibility, "weightVisibility");
  checkNonNeg(weightTtc, "weightTtc");
  checkNonNeg(weightDistance, "weightDistance");
  checkNonNeg(terminalWeight, "terminalWeight");
  checkNonNeg(weightTiltLimit, "weightTiltLimit");
  checkNonNeg(weightSafetyDistance, "weightSafetyDistance");
  if (!std::isfinite(tiltMax) || tiltMax <= 0 || tiltMax >= M_PI)
    fail("tiltMax must be in (0, pi) rad");
  if (!std::isfinite(tiltSafety) || tiltSafety <= 0)
    fail("tiltSafety must be finite and > 0 rad");
  if (constraint != CONSTRAINT_NONE && constraint != CONSTRAINT_TTC && constraint != CONSTRAINT_DISTANCE)
    fail("constraint must be CONSTRAINT_NONE, CONSTRAINT_TTC or CONSTRAINT_DISTANCE");
  if (visibility != VISIBILITY_OFF && visibility != VISIBILITY_ACTUAL && visibility != VISIBILITY_VIRTUAL)
    fail("visibility must be VISIBILITY_OFF, VISIBILITY_ACTUAL or VISIBILITY_VIRTUAL");
  if (solver != SOLVER_STRUCTURED && solver != SOLVER_CERES)
    fail("solver must be SOLVER_STRUCTURED or SOLVER_CERES");
  if (outageMode != OUTAGE_REPLAY && outageMode != OUTAGE_PROPAGATE)
    fail("outageMode must be OUTAGE_REPLAY or OUTAGE_PROPAGATE");
  if (!std::isfinite(tcMin) || tcMin <= 0)
    fail("tcMin must be > 0");
  if (!std::isfinite(distanceMin) || distanceMin < 0)
    fail("distanceMin must be >= 0");
  if (!std::isfinite(safetyDistanceMargin) || safetyDistanceMargin < 0)
    fail("safetyDistanceMargin must be >= 0");
  if (!std::isfinite(thrustMin) || !std::isfinite(thrustMax) || thrustMin < 0 || thrustMin > thrustMax)
    fail("thrust limits must satisfy 0 <= thrustMin <= thrustMax");
  if (!std::isfinite(rateXYMax) || !std::isfinite(rateZMax) || rateXYMax < 0 || rateZMax < 0)
    fail("rate limits must be finite and >= 0");
  if (maxIterations == 0)
    fail("maxIterations must be > 0");
  if (!std::isfinite(maxSolveTime) || maxSolveTime <= 0)
    fail("maxSolveTime must be > 0");
  if (!std::isfinite(outageTimeout) || outageTimeout < 0)
    fail("outageTimeout must be >= 0");
  checkVec(desiredRelativePosition, "desiredRelativePosition", false);
  if (desiredRelativePosition.frobeniusNorm() > 1e6)
    fail("desiredRelativePosition must be smaller than 1e6 m");
  checkVec(drag, "drag", true);
  if (!std::isfinite(actuationDelay) || actuationDelay < 0 || actuationDelay > dt)
    fail("actuationDelay must be in [0, dt]");
  if (!std::isfinite(disturbanceTimeConstant) || disturbanceTimeConstant < 0 || disturbanceTimeConstant > 1e3)
    fail("disturbanceTimeConstant must be in [0, 1e3] s (0: off)");
  if (!std::isfinite(disturbanceMax) || !(disturbanceMax > 0) || disturbanceMax > vpStandardGravity) {
    char what[64];
    std::snprintf(what, sizeof(what), "disturbanceMax must be in (0, %g] m/s^2", vpStandardGravity);
    fail(what);
  }
}

void vpServoNMPCConfig::buildFrom(const vpCameraParameters &cam_, const vpHomogeneousMatrix &bMc, double uMin,
                                  double uMax, double vMin, double vMax, double rStar)
{
  if (!std::isfinite(rStar) || !(rStar > 0.0))
    throw vpServoException(vpServoException::servoError, "vpServoNMPCConfig::buildFrom(): rStar must be > 0 (got %g)",
                           rStar);
  vpServoNMPCConfig c = *this;
  c.cam = cam_;
  c.boundUMin = uMin;
  c.boundUMax = uMax;
  c.boundVMin = vMin;
  c.boundVMax = vMax;
  c.p_BC = vpColVector(bMc.getTranslationVector());
  c.R_BC = bMc.getRotationMatrix();
  c.desiredRelativePosition = vpColVector({rStar + c.p_BC[0], 0.0, 0.0});
  c.validate();
  *this = c;
}
