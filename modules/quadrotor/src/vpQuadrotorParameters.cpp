#include <visp3/quadrotor/vpQuadrotorParameters.h>

#include <cmath>
#include <string>

#include <visp3/core/vpException.h>

namespace {

void checkPositive(double v, const char *name)
{
  if (!std::isfinite(v) || v <= 0.0) {
    throw vpException(vpException::badValue, "vpQuadrotorParameters: %s must be finite and > 0 (got %.15g)", name, v);
  }
}

void checkVec3(const vpColVector &v, const char *name, bool strictlyPositive)
{
  if (v.size() != 3) {
    throw vpException(vpException::dimensionError, "vpQuadrotorParameters: %s must have 3 elements", name);
  }
  for (unsigned int i = 0; i < 3; ++i) {
    if (!std::isfinite(v[i]) || v[i] < 0.0 || (strictlyPositive && v[i] == 0.0)) {
      throw vpException(vpException::badValue, "vpQuadrotorParameters: %s[%u] is invalid (%.15g)", name, i, v[i]);
    }
  }
}
} // namespace

vpQuadrotorParameters::vpQuadrotorParameters()
    : mass(0.68), inertia(vpColVector({0.007, 0.007, 0.012})), gravity(vpStandardGravity), thrustMin(0.0),
      thrustMax(25.0), thrustTimeConstant(0.03), rateMax(vpColVector({10.0, 10.0, 4.0})),
      torqueMax(vpColVector({1.0, 1.0, 0.2})), torqueTimeConstant(0.02), rateKp(vpColVector({20.0, 20.0, 10.0})),
      rateKi(vpColVector({0.0, 0.0, 0.0})), rateKd(vpColVector({0.0, 0.0, 0.0})),
      dragCoefficients(vpColVector({0.10, 0.10, 0.05})), innerRate(1000.0), thrustGain(1.0)
{
}

void vpQuadrotorParameters::validate() const
{
  checkPositive(mass, "mass");
  checkVec3(inertia, "inertia", true);
  checkPositive(gravity, "gravity");
  if (!std::isfinite(thrustMin) || thrustMin < 0.0) {
    throw vpException(vpException::badValue, "vpQuadrotorParameters: thrustMin must be finite and >= 0");
  }
  checkPositive(thrustMax, "thrustMax");
  if (thrustMax <= thrustMin) {
    throw vpException(vpException::badValue, "vpQuadrotorParameters: thrustMax must exceed thrustMin");
  }
  checkPositive(thrustTimeConstant, "thrustTimeConstant");
  checkVec3(rateMax, "rateMax", true);
  checkVec3(torqueMax, "torqueMax", true);
  checkPositive(torqueTimeConstant, "torqueTimeConstant");
  checkVec3(rateKp, "rateKp", false);
  checkVec3(rateKi, "rateKi", false);
  checkVec3(rateKd, "rateKd", false);
  checkVec3(dragCoefficients, "dragCoefficients", false);
  checkPositive(thrustGain, "thrustGain");
  if (!std::isfinite(innerRate) || innerRate < 500.0) {
    throw vpException(vpException::badValue, "vpQuadrotorParameters: innerRate must be >= 500 Hz (got %.15g)",
                      innerRate);
  }
}
