#include <visp3/nmpc/vpServoNMPCCameraConfig.h>
#include <visp3/vs/vpServoException.h>

#include <cmath>
#include <string>

namespace {
[[noreturn]] void fail(const std::string &what)
{
  throw vpServoException(vpServoException::servoError, "vpServoNMPCCameraConfig: %s", what.c_str());
}
void checkNonNeg(double v, const char *name)
{
  if (!std::isfinite(v) || v < 0)
    fail(std::string(name) + " must be finite and >= 0");
}
void checkPos(double v, const char *name)
{
  if (!std::isfinite(v) || v <= 0)
    fail(std::string(name) + " must be finite and > 0");
}
} // namespace

vpColVector vpServoNMPCCameraConfig::defaultTwistMax()
{
  vpColVector v(6, 0.5);
  v[3] = v[4] = v[5] = 1.0;
  return v;
}

void vpServoNMPCCameraConfig::validate() const
{
  if (horizon == 0 || horizon > 200)
    fail("horizon must be in [1, 200]");
  if (!std::isfinite(dt) || dt <= 0 || dt > 1.0)
    fail("dt must be in (0, 1] s");
  const double px = cam.get_px(), py = cam.get_py(), u0 = cam.get_u0(), v0 = cam.get_v0();
  if (!std::isfinite(px) || !std::isfinite(py) || px <= 0 || py <= 0 || !std::isfinite(u0) || !std::isfinite(v0))
    fail("camera intrinsics must be finite with px, py > 0");
  if (!std::isfinite(boundUMin) || !std::isfinite(boundUMax) || !std::isfinite(boundVMin) ||
      !std::isfinite(boundVMax) || boundUMin >= boundUMax || boundVMin >= boundVMax)
    fail("image bound must be finite and non-empty (uMin < uMax, vMin < vMax)");
  if (boundUMin >= u0 || boundUMax <= u0 || boundVMin >= v0 || boundVMax <= v0)
    fail("image bound must contain the principal point (u0, v0)");
  checkNonNeg(weightTangent, "weightTangent");
  checkNonNeg(weightRange, "weightRange");
  checkNonNeg(terminalWeight, "terminalWeight");
  checkNonNeg(weightTranslation, "weightTranslation");
  checkNonNeg(weightRotation, "weightRotation");
  checkNonNeg(weightTranslationChange, "weightTranslationChange");
  checkNonNeg(weightRotationChange, "weightRotationChange");
  checkNonNeg(weightImageBound, "weightImageBound");
  checkNonNeg(weightDistance, "weightDistance");
  checkNonNeg(distanceMin, "distanceMin");
  checkPos(imageBoundSmoothing, "imageBoundSmoothing");
  checkPos(distanceSmoothing, "distanceSmoothing");
  if (twistMax.size() != 6)
    fail("twistMax must have 6 entries");
  for (unsigned int j = 0; j < 6; ++j)
    if (!std::isfinite(twistMax[j]) || twistMax[j] <= 0 || twistMax[j] > 1e3)
      fail("twistMax entries must be in (0, 1e3]");
  if (maxIterations == 0 || maxIterations > 1000)
    fail("maxIterations must be in [1, 1000]");
  checkPos(maxSolveTime, "maxSolveTime");
}
