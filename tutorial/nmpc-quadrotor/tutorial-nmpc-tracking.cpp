/*
 * Tutorial (doc/tutorial-nmpc-tracking.md): a quadrotor follows a target swung back and forth (the gate: 1.5 m of
 * amplitude, 2 m/s peak) at 2 m with vpServoNMPCTracking, on the truth simulator of modules/quadrotor.
 *
 *   tutorial-nmpc-tracking [--duration SECONDS]     (default 20 s)
 *
 * Prints the time, the true range and the command every 0.5 s, then the mean |range - r*| over the second half of
 * the flight and the smallest range.
 */
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>

//! [Include]
#include <visp3/nmpc/vpServoNMPCTracking.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>
#include <visp3/quadrotor/vpQuadrotorSimulator.h>
//! [Include]

int main(int argc, char **argv)
{
  double duration = 20.0;
  if (argc == 3 && std::strcmp(argv[1], "--duration") == 0) {
    char *end = nullptr;
    duration = std::strtod(argv[2], &end);
    if (*end != '\0' || !(duration >= 1 && duration <= 600)) {
      std::cerr << "error: --duration must be a number of seconds in [1, 600]\n";
      return 2;
    }
  } else if (argc != 1) {
    std::cerr << "usage: " << argv[0] << " [--duration SECONDS]\n";
    return 2;
  }
  try {
    //! [World]
    // The gate scenario's world: vehicle, camera (752x480, 0.1 m ahead), and the target swung along x.
    const vpQuadrotorScenario gate("gate");
    vpQuadrotorSimulator sim(gate.vehicleParameters());
    sim.setState(gate.startState());
    vpCameraSensorModel camera = gate.makeCamera();
    const vpSimulatedTarget target = gate.makeTarget();
    //! [World]

    //! [Config]
    vpServoNMPCTrackingConfig cfg; // the library defaults: the configuration every flight is measured with
    const double dt = 0.05, rStar = 2.0;
    cfg.buildFrom(gate.cameraParameters(), camera.get_bMc(), 97.5, 654.5, 72.0, 408.0, rStar, dt);
    // What belongs to this vehicle: its linear drag and the lag of its body-rate loop (1 / K_p).
    const vpQuadrotorParameters vehicle = gate.vehicleParameters();
    cfg.task.drag = vehicle.dragCoefficients;
    cfg.task.actuationDelay = std::min(dt, 1.0 / vehicle.rateKp[1]);
    // What belongs to this detector: its pixel and relative range noise.
    cfg.estimator.pixelNoise = 0.5;
    cfg.estimator.rangeNoise = 0.005;
    vpServoNMPCTracking tracking(cfg);
    //! [Config]

    const int steps = static_cast<int>(duration / dt + 0.5);
    double errorSum = 0.0, minRange = 1e9;
    int errorCount = 0;
    //! [Loop]
    for (int k = 0; k < steps; ++k) {
      const double t = k * dt;
      const vpQuadrotorState x = sim.getState();
      const vpCameraMeasurement m = camera.measure(x.wMb(), target.position(t)); // the detector
      vpColVector u; // [c, wx, wy, wz]: mass-normalised thrust (m/s^2) and body rates (rad/s)
      if (m.valid) {
        vpFeatureSphereSO3 s;
        s.buildFrom(m.bearing, m.range);
        u = tracking.computeControlLaw(s, x.v_W, x.q_WB);
      } else {
        u = tracking.computeControlLawWithoutMeasurement(x.v_W, x.q_WB);
      }
      sim.step(u, dt);
      //! [Loop]

      // The truth, from the simulator: the camera-to-target range.
      const vpCameraMeasurement truth = camera.project(x.wMb(), target.position(t));
      minRange = std::min(minRange, truth.range);
      if (t >= 0.5 * duration) {
        errorSum += std::abs(truth.range - rStar);
        ++errorCount;
      }
      if (k % 10 == 0)
        std::cout << t << " " << truth.range << " " << u[0] << " " << u[1] << " " << u[2] << " " << u[3] << "\n";
    }
    std::cout << "range_error_mean_m " << errorSum / std::max(1, errorCount) << "\nmin_range_m " << minRange << "\n";
  } catch (const vpException &e) {
    std::cerr << "error: " << e.getStringMessage() << "\n";
    return 1;
  }
  return 0;
}
