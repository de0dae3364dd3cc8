#include <visp3/quadrotor/vpCameraMeasurement.h>

vpCameraMeasurement::vpCameraMeasurement()
    : valid(false), inFront(false), inImage(false), dropped(false), u(0.0), v(0.0), bearing(3, 0.0), range(0.0),
      cP(3, 0.0), stepIndex(-1)
{
  bearing[2] = 1.0;
}
