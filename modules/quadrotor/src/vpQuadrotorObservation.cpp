#include <visp3/quadrotor/vpQuadrotorObservation.h>

vpQuadrotorObservation::vpQuadrotorObservation()
    : time(0.0), measurementValid(false), u(0.0), v(0.0), bearing(3, 0.0), range(0.0), v_W(3, 0.0),
      q_WB(0.0, 0.0, 0.0, 1.0), targetVelocityKnown(false), targetVelocity_W(3, 0.0)
{
  bearing[2] = 1.0;
}
