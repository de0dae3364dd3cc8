#include <visp3/quadrotor/vpQuadrotorScenarioOptions.h>

#include <cmath>

#include <visp3/core/vpException.h>
#include <visp3/quadrotor/vpOptionCheck.h>

namespace {
//! Largest magnitude of a field without a physical bound: beyond it the products of the simulation (positions,
//! pixels, ranges) overflow to inf and a run would log garbage as valid measurements.
const double kMaxMagnitude = 1e6;

void checkRoomAxis(const char *minField, const char *maxField, const char *minParam, const char *maxParam,
                   const std::optional<double> &lo, const std::optional<double> &hi)
{
  if (lo.has_value() != hi.has_value() || (lo && !(*lo < *hi)))
    throw vpException(vpException::badValue,
                      "bad values for vpQuadrotorSimulationOptions::%s and ::%s (parameters '%s' and '%s'): need both, "
                      "min < max",
                      minField, maxField, minParam, maxParam);
  if (lo) {
    vpCheckOptionValue("vpQuadrotorSimulationOptions", minField, minParam, *lo, -kMaxMagnitude, kMaxMagnitude);
    vpCheckOptionValue("vpQuadrotorSimulationOptions", maxField, maxParam, *hi, -kMaxMagnitude, kMaxMagnitude);
  }
}

//! A focal length gives a plausible camera only with its image side: the field of view 2 atan(side / (2 f)) must lie
//! in [1, 170] deg. Outside, a pinhole camera is not what the sensor model stands for, and the pixel errors (and so the
//! commands) reach absurd magnitudes that would be reported as valid.
void checkFieldOfView(const char *focalParam, const char *sideParam, double f, double side)
{
  const double minDeg = 1.0, maxDeg = 170.0, toRad = M_PI / 180.0;
  const double fMin = 0.5 * side / std::tan(0.5 * maxDeg * toRad), fMax = 0.5 * side / std::tan(0.5 * minDeg * toRad);
  if (f >= fMin && f <= fMax)
    return;
  const double fovDeg = 2.0 * std::atan(0.5 * side / f) / toRad;
  throw vpException(vpException::badValue,
                    "bad value %.15g for vpCameraSensorModelOptions::%s (parameter '%s'): a field of view of %.6g deg "
                    "with %s = %.15g (allowed %g to %g deg: %s in [%.6g, %.6g] px)",
                    f, focalParam, focalParam, fovDeg, sideParam, side, minDeg, maxDeg, focalParam, fMin, fMax);
}

//! The stationary preset named \e name with its target moving (\e motion from x = \e x at \e speed, \e amplitude),
//! the camera at \e rStar from it, flown for 20 s.
vpQuadrotorScenarioOptions movingTarget(const char *name, vpSimulatedTargetOptions::vpMotion motion, double x,
                                        double rStar, double speed, double amplitude)
{
  vpQuadrotorScenarioOptions o;
  o.name = name;
  o.target.motion = motion;
  o.target.x = x;
  o.simulation.rStar = rStar;
  o.target.speed = speed;
  o.target.amplitude = amplitude;
  o.simulation.duration = 20;
  return o;
}
} // namespace

void vpQuadrotorSimulationOptions::validate() const
{
  const char *o = "vpQuadrotorSimulationOptions";
  const double m = kMaxMagnitude;
  vpCheckOptionValue(o, "startX", "start_x", startX, -m, m);
  vpCheckOptionValue(o, "startY", "start_y", startY, -m, m);
  vpCheckOptionValue(o, "startZ", "start_z", startZ, -m, m);
  vpCheckOptionValue(o, "startYawDeg", "start_yaw_deg", startYawDeg, -360, 360);
  vpCheckOptionValue(o, "startVx", "start_vx", startVx, -50, 50);
  vpCheckOptionValue(o, "startVy", "start_vy", startVy, -50, 50);
  vpCheckOptionValue(o, "startVz", "start_vz", startVz, -50, 50);
  vpCheckOptionValue(o, "rStar", "r_star", rStar, 0, m, true);
  vpCheckOptionValue(o, "velocityNoise", "velocity_noise", velocityNoise, 0, m);
  vpCheckOptionValue(o, "attitudeNoiseDeg", "attitude_noise_deg", attitudeNoiseDeg, 0, 90);
  vpCheckOptionValue(o, "duration", "duration", duration, 0, 3600, true);
  vpCheckOptionValue(o, "dt", "dt", dt, 0, 1, true);
  vpCheckOptionValue(o, "rateXYMax", "rate_xy_max", rateXYMax, 0, 100, true);
  vpCheckOptionValue(o, "rateZMax", "rate_z_max", rateZMax, 0, 100, true);
  vpCheckOptionValue(o, "thrustMax", "thrust_max", thrustMax, 0, 1000, true);
  checkRoomAxis("roomXMin", "roomXMax", "room_x_min", "room_x_max", roomXMin, roomXMax);
  checkRoomAxis("roomYMin", "roomYMax", "room_y_min", "room_y_max", roomYMin, roomYMax);
  checkRoomAxis("roomZMin", "roomZMax", "room_z_min", "room_z_max", roomZMin, roomZMax);
  if (roomXMin.has_value() != roomYMin.has_value() || roomXMin.has_value() != roomZMin.has_value())
    throw vpException(vpException::badValue, "bad room in vpQuadrotorSimulationOptions (parameters 'room_*'): set "
                                             "the three axes or none");
  // The step count is an int and the log holds every step: bound it before it overflows or exhausts memory.
  const double maxSteps = 1e7, steps = std::round(duration / dt);
  if (!(steps >= 1.0 && steps <= maxSteps))
    throw vpException(vpException::badValue,
                      "bad values for parameters 'duration' (%.15g) and 'dt' (%.15g): %.15g steps (allowed 1 to %.15g)",
                      duration, dt, steps, maxSteps);
}

void vpCameraSensorModelOptions::validate() const
{
  const char *o = "vpCameraSensorModelOptions";
  const double m = kMaxMagnitude;
  vpCheckOptionValue(o, "fx", "fx", fx, 0, m, true);
  vpCheckOptionValue(o, "fy", "fy", fy, 0, m, true);
  if (u0)
    vpCheckOptionValue(o, "u0", "u0", *u0, -m, m);
  if (v0)
    vpCheckOptionValue(o, "v0", "v0", *v0, -m, m);
  vpCheckOptionValue(o, "imageWidth", "image_w", imageWidth, 1, 100000);
  vpCheckOptionValue(o, "imageHeight", "image_h", imageHeight, 1, 100000);
  checkFieldOfView("fx", "image_w", fx, imageWidth);
  checkFieldOfView("fy", "image_h", fy, imageHeight);
  vpCheckOptionValue(o, "boundWidth", "bound_w", boundWidth, 0, imageWidth, true);
  vpCheckOptionValue(o, "boundHeight", "bound_h", boundHeight, 0, imageHeight, true);
  vpCheckOptionValue(o, "tiltDeg", "camera_tilt_deg", tiltDeg, -89, 89);
  vpCheckOptionValue(o, "offsetX", "camera_x", offsetX, -m, m);
  vpCheckOptionValue(o, "pixelNoise", "pixel_noise", pixelNoise, 0, m);
  vpCheckOptionValue(o, "rangeNoise", "range_noise", rangeNoise, 0, 1);
  vpCheckOptionValue(o, "dropout", "dropout", dropout, 0, 0.99);
  vpCheckOptionValue(o, "dropoutBurst", "dropout_burst", dropoutBurst, 1, 100000);
  vpCheckOptionValue(o, "latencySteps", "latency_steps", latencySteps, 0, 1000);
  vpCheckOptionValue(o, "tagSize", "tag_size", tagSize, 1e-4, 1e4); // the AprilTag detector's range
  if (tagDetection != TAG_DETECTION_ROI && tagDetection != TAG_DETECTION_FULL)
    throw vpException(vpException::badValue, "bad value %d for vpCameraSensorModelOptions::tagDetection", tagDetection);
}

void vpSimulatedTargetOptions::validate() const
{
  const char *o = "vpSimulatedTargetOptions";
  const double m = kMaxMagnitude;
  if (motion != MOTION_STATIONARY && motion != MOTION_S_PATH && motion != MOTION_GATE)
    throw vpException(vpException::badValue, "bad value %d for vpSimulatedTargetOptions::motion", motion);
  vpCheckOptionValue(o, "x", "target_x", x, -m, m);
  vpCheckOptionValue(o, "y", "target_y", y, -m, m);
  vpCheckOptionValue(o, "z", "target_z", z, -m, m);
  vpCheckOptionValue(o, "speed", "target_speed", speed, 0, 50);
  vpCheckOptionValue(o, "amplitude", "target_amplitude", amplitude, 0, m, true);
  vpCheckOptionValue(o, "period", "target_period", period, 0, m, true);
  vpCheckOptionValue(o, "headingDeg", "target_heading_deg", headingDeg, -360, 360);
  vpCheckOptionValue(o, "ramp", "target_ramp", ramp, 0, 3600);
}

void vpQuadrotorScenarioOptions::validate() const
{
  simulation.validate();
  camera.validate();
  target.validate();
}

vpQuadrotorScenarioOptions vpQuadrotorScenarioOptions::stationary()
{
  return vpQuadrotorScenarioOptions(); // the defaults at the declarations
}

vpQuadrotorScenarioOptions vpQuadrotorScenarioOptions::moving()
{
  // S path from (3, 0, 1); the camera (0.1 m ahead of the body origin) starts exactly r* = 3 m behind.
  vpQuadrotorScenarioOptions o = movingTarget("moving", vpSimulatedTargetOptions::MOTION_S_PATH, 3, 3, 3.6, 3);
  o.simulation.startX = -0.1;
  o.target.period = 4;
  return o;
}

vpQuadrotorScenarioOptions vpQuadrotorScenarioOptions::gate()
{
  vpQuadrotorScenarioOptions o = movingTarget("gate", vpSimulatedTargetOptions::MOTION_GATE, 4, 2, 2, 1.5);
  o.camera.tagSize = 0.5; // met at ~2 m: a smaller tag stays in the image
  return o;
}

vpQuadrotorScenarioOptions vpQuadrotorScenarioOptions::experiment()
{
  // An indoor test: a 5 m x 4.3 m x 3 m room, a 0.75 m target moved back and forth by hand (here a sinusoid
  // across the line of sight, amplitude 1.5 m, peak 2 m/s: 2.7 m/s^2, what a 15 deg roll gives), the left imager
  // of a RealSense D435i at 1280 x 640 (fx = fy = 640 / tan(43.5 deg) = 674.4: the datasheet's 87 deg horizontal
  // field of view over 1280 px; 640 of its 720 rows), velocity from a tracking camera (0.03 m/s noise), bearing
  // and range from the detection (1 px, 2 %), one frame of latency.
  vpQuadrotorScenarioOptions o = movingTarget("experiment", vpSimulatedTargetOptions::MOTION_GATE, 3.2, 2, 2, 1.5);
  o.simulation.roomXMin = 0.0;
  o.simulation.roomXMax = 5.0;
  o.simulation.roomYMin = -2.15;
  o.simulation.roomYMax = 2.15;
  o.simulation.roomZMin = 0.0;
  o.simulation.roomZMax = 3.0;
  o.target.z = 1.5;
  o.target.headingDeg = 90;
  o.simulation.startX = 1.1;
  o.simulation.startZ = 1.5;
  o.target.ramp = 3; // a hand starts gently: 3 s to full amplitude
  o.camera.imageWidth = 1280;
  o.camera.imageHeight = 640;
  o.camera.fx = 674.4;
  o.camera.fy = 674.4;
  o.camera.boundWidth = 948;
  o.camera.boundHeight = 448;
  o.camera.pixelNoise = 1.0;
  o.camera.rangeNoise = 0.02;
  o.camera.latencySteps = 1;
  o.simulation.velocityNoise = 0.03;
  o.camera.tagSize = 0.75;
  return o;
}

vpQuadrotorScenarioOptions vpQuadrotorScenarioOptions::preset(const std::string &name)
{
  if (name == "stationary")
    return stationary();
  if (name == "moving")
    return moving();
  if (name == "gate")
    return gate();
  if (name == "experiment")
    return experiment();
  throw vpException(vpException::badValue, "unknown scenario '%s' (expected stationary, moving, gate or experiment)",
                    name.c_str());
}
