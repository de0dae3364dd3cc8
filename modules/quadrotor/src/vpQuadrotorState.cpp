#include <visp3/quadrotor/vpQuadrotorState.h>

#include <algorithm>
#include <cmath>

vpQuadrotorState::vpQuadrotorState()
    : p_W(3, 0.0), v_W(3, 0.0), q_WB(0.0, 0.0, 0.0, 1.0), w_B(3, 0.0), thrust(vpStandardGravity), torque_B(3, 0.0)
{
}

vpQuadrotorState vpQuadrotorState::atRest(double x, double y, double z, double yaw, double gravity)
{
  vpQuadrotorState s;
  s.p_W[0] = x;
  s.p_W[1] = y;
  s.p_W[2] = z;
  s.q_WB = vpQuaternionVector(0.0, 0.0, std::sin(0.5 * yaw), std::cos(0.5 * yaw));
  s.thrust = gravity;
  return s;
}

vpRotationMatrix vpQuadrotorState::wRb() const
{
  return vpRotationMatrix(q_WB);
}

vpHomogeneousMatrix vpQuadrotorState::wMb() const
{
  return vpHomogeneousMatrix(vpTranslationVector(p_W[0], p_W[1], p_W[2]), wRb());
}

vpColVector vpQuadrotorState::rollPitchYaw() const
{
  const vpRotationMatrix R = wRb();
  vpColVector rpy(3);
  rpy[0] = std::atan2(R[2][1], R[2][2]);
  const double s = std::max(-1.0, std::min(1.0, -R[2][0]));
  rpy[1] = std::asin(s);
  rpy[2] = std::atan2(R[1][0], R[0][0]);
  return rpy;
}
