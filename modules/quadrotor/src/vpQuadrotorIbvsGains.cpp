#include <visp3/quadrotor/vpQuadrotorIbvsGains.h>

#include <cmath>

#include <visp3/core/vpException.h>
#include <visp3/quadrotor/vpOptionCheck.h>

namespace {
void check(const char *field, double x, double lo, double hi, bool loOpen)
{
  vpCheckOptionValue("vpQuadrotorIbvsGains", field, nullptr, x, lo, hi, loOpen);
}
} // namespace

void vpQuadrotorIbvsGains::validate() const
{
  const double m = 1e6;
  check("lambdaZero", lambdaZero, 0, m, true);
  check("lambdaInfinity", lambdaInfinity, 0, m, true);
  check("lambdaSlope", lambdaSlope, 0, m, true);
  check("integralGain", integralGain, 0, m, false);
  check("integralLimit", integralLimit, 0, m, true);
  check("motionFilterTimeConstant", motionFilterTimeConstant, 0, m, false);
  check("maxSpeed", maxSpeed, 0, m, true);
  check("maxYawRate", maxYawRate, 0, m, true);
  check("velocityGain", velocityGain, 0, m, true);
  check("maxTilt", maxTilt, 0, 80.0 * (M_PI / 180.0), true); // 80 deg, as the degrees of a command line convert
  check("attitudeGain", attitudeGain, 0, m, true);
  check("maxRate", maxRate, 0, m, true);
  check("maxThrust", maxThrust, 0, m, true);
  check("holdTimeout", holdTimeout, 0, m, false);
  check("gravity", gravity, 0, m, true);
}
