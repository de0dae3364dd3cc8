/*
 * Tutorial (doc/tutorial-nmpc.md): a quadrotor flies to 2 m from a stationary target with vpServoNMPC and the
 * spherical feature vpFeatureSphereSO3, on the truth simulator of modules/quadrotor.
 *
 *   tutorial-nmpc-sphere-so3 [--duration SECONDS]     (default 12 s)
 *
 * Prints one line per control step: time, true camera-target range, command [c, wx, wy, wz]. Writes nothing else.
 */
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <string>

//! [Include]
#include <visp3/core/vpException.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpTranslationVector.h>
#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/quadrotor/vpCameraSensorModel.h>
#include <visp3/quadrotor/vpQuadrotorSimulator.h>
#include <visp3/quadrotor/vpSimulatedTarget.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
//! [Include]

int main(int argc, char **argv)
{
  double duration = 12.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--duration") == 0 && i + 1 < argc) {
      char *end = nullptr;
      duration = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(duration > 0 && duration <= 600)) {
        std::cerr << "error: --duration must be a number of seconds in (0, 600]\n";
        return 2;
      }
    } else {
      std::cerr << "usage: " << argv[0] << " [--duration SECONDS]\n";
      return std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0 ? 0 : 2;
    }
  }
  try {
    //! [Simulator]
    // The vehicle hovers at 1 m; the target is 20 m ahead at the same height.
    vpQuadrotorSimulator sim;
    sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
    const vpSimulatedTarget target = vpSimulatedTarget::stationary(vpColVector({20.0, 0.0, 1.0}));
    // A front-looking 752x480 camera, 0.1 m ahead of the body origin, noise free.
    const vpCameraParameters cam(448.1, 448.1, 376.0, 240.0);
    vpCameraSensorModel camera(cam, 752, 480, vpColVector({0.1, 0.0, 0.0}), 0.0);
    //! [Simulator]

    //! [Task]
    // Same camera in the task; the image bound is the central 557x336 px; desired range r* = 2 m.
    const double rStar = 2.0;
    vpServoNMPCConfig config;
    config.buildFrom(cam, camera.get_bMc(), 376.0 - 278.5, 376.0 + 278.5, 240.0 - 168.0, 240.0 + 168.0, rStar);
    vpServoNMPC task(config); // horizon N = 20 steps of dt = 0.05 s
    //! [Task]

    const double dt = config.dt;
    const int steps = static_cast<int>(duration / dt + 0.5);
    double range = 0.0;
    std::cout << std::fixed << std::setprecision(3) << "# t [s], range [m], c [m/s^2], wx wy wz [rad/s]\n";
    //! [Loop]
    for (int k = 0; k < steps; ++k) {
      // Measure: bearing (unit, camera frame) and range of the target, as a detector would give them.
      const vpQuadrotorState x = sim.getState();
      const vpCameraMeasurement m = camera.measure(x.wMb(), target.position(sim.getTime()));
      vpColVector u; // [c, wx, wy, wz]: mass-normalised thrust (m/s^2) and body rates (rad/s)
      if (m.valid) {
        vpFeatureSphereSO3 s;
        s.buildFrom(m.bearing, m.range);
        u = task.computeControlLaw(s, x.v_W, x.q_WB);
      } else {
        u = task.computeControlLawWithoutMeasurement(x.v_W, x.q_WB); // target not seen: propagate, then hover
      }
      sim.step(u, dt);

      // The truth, from the simulator and not from the task: distance from the camera centre to the target.
      const vpHomogeneousMatrix wMc = sim.getState().wMb() * camera.get_bMc();
      const vpTranslationVector c_T = wMc.inverse() * vpTranslationVector(target.position(sim.getTime()));
      range = c_T.frobeniusNorm();
      std::cout << sim.getTime() << " " << range << " " << u[0] << " " << u[1] << " " << u[2] << " " << u[3] << "\n";
    }
    //! [Loop]
    std::cout << "final range " << range << " m, desired " << rStar << " m\n";
  } catch (const vpException &e) {
    std::cerr << "error: " << e.getStringMessage() << "\n";
    return 1;
  }
  return 0;
}
