/*
 * Typed options of a flight scenario: simulation, camera measurement model and target motion, and the presets.
 */
#ifndef VP_QUADROTOR_SCENARIO_OPTIONS_H
#define VP_QUADROTOR_SCENARIO_OPTIONS_H

#include <optional>
#include <string>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpConfig.h>
#include <visp3/vispnmpc_config.h>

/*!
  \struct vpQuadrotorSimulationOptions
  \ingroup group_quadrotor
  \brief Vehicle start, task standoff, vehicle limits, state-sensor noise, timing and room of a vpQuadrotorScenario.

  The name in parentheses after each field is its scenario parameter name (doc/simulator.md, the runner's
  <tt>--set name=value</tt>). Defaults: the \c stationary scenario.

  \code
  vpQuadrotorScenarioOptions o = vpQuadrotorScenarioOptions::gate();
  o.simulation.duration = 5.0;
  o.validate();
  \endcode
*/
struct VISPNMPC_EXPORT vpQuadrotorSimulationOptions
{
  double startX = 0.0;           //!< Vehicle start position x in W [m] (start_x).
  double startY = 0.0;           //!< Vehicle start position y in W [m] (start_y).
  double startZ = 1.0;           //!< Vehicle start position z in W [m] (start_z).
  double startYawDeg = 0.0;      //!< Vehicle start yaw [deg], in [-360, 360] (start_yaw_deg).
  double startVx = 0.0;          //!< Vehicle start velocity x in W [m/s], in [-50, 50] (start_vx).
  double startVy = 0.0;          //!< Vehicle start velocity y in W [m/s], in [-50, 50] (start_vy).
  double startVz = 0.0;          //!< Vehicle start velocity z in W [m/s], in [-50, 50] (start_vz).
  double rStar = 2.0;            //!< Desired camera-to-target range r* [m], > 0 (r_star).
  double velocityNoise = 0.0;    //!< Std of the measured vehicle velocity per axis [m/s], >= 0 (velocity_noise).
  double attitudeNoiseDeg = 0.0; //!< Std of the measured attitude per axis [deg], in [0, 90] (attitude_noise_deg).
  double duration = 15.0;        //!< Flight duration [s], in (0, 3600] (duration).
  double dt = 0.05;              //!< Control period [s], in (0, 1] (dt).
  unsigned int seed = 1;         //!< Seed of the camera noise and dropouts; the state sensor uses seed + 7919 (seed).
  //! The observation carries the true target velocity (share_target_velocity = 1).
  bool shareTargetVelocity = false;
  double rateXYMax = 3.0;  //!< Roll/pitch body-rate limit both controllers respect [rad/s], in (0, 100] (rate_xy_max).
  double rateZMax = 1.5;   //!< Yaw body-rate limit both controllers respect [rad/s], in (0, 100] (rate_z_max).
  double thrustMax = 20.0; //!< Mass-normalised thrust limit [m/s^2], in (0, 1000] (thrust_max).
  //! \name Room
  //! Walls of a room in W [m] (room_x_min .. room_z_max): set all of an axis or none; unset: no room. Counted in
  //! vpFlightMetrics::roomViolations.
  //! @{
  std::optional<double> roomXMin; //!< Wall at the smallest x [m] (room_x_min).
  std::optional<double> roomXMax; //!< Wall at the largest x [m] (room_x_max).
  std::optional<double> roomYMin; //!< Wall at the smallest y [m] (room_y_min).
  std::optional<double> roomYMax; //!< Wall at the largest y [m] (room_y_max).
  std::optional<double> roomZMin; //!< Floor [m] (room_z_min).
  std::optional<double> roomZMax; //!< Ceiling [m] (room_z_max).
  //! @}

  //! True when the room is set.
  bool hasRoom() const { return roomXMin.has_value(); }
  /*!
    \exception vpException::badValue naming the field (and its parameter name) and the allowed range; also when
    |value| > 1e6 for a field without a finite bound, when round(duration / dt) is not in [1, 1e7], or when a room
    axis is half set or has min >= max.
  */
  void validate() const;
};

/*!
  \struct vpCameraSensorModelOptions
  \ingroup group_quadrotor
  \brief Camera of a vpQuadrotorScenario: intrinsics, image and bound, mounting, and the measurement model (noise,
  dropouts, latency) of vpCameraSensorModel, and the AprilTag target of image-in-the-loop runs.

  Defaults: a 752 x 480 camera with an 80 deg horizontal field of view (fx = fy = 448.1), bound 557 x 336, principal
  point at the image centre, 0.1 m ahead of the body origin, level.
*/
struct VISPNMPC_EXPORT vpCameraSensorModelOptions
{
  //! AprilTag detection of image-in-the-loop runs (tag_detection).
  enum vpTagDetection
  {
    TAG_DETECTION_ROI, //!< region of interest around the last detection, adaptive decimation, full-frame fallback (roi)
    TAG_DETECTION_FULL //!< every full frame at decimation 1 (full)
  };
  double fx = 448.1;              //!< Focal length along u [px], > 0 (fx).
  double fy = 448.1;              //!< Focal length along v [px], > 0 (fy).
  std::optional<double> u0;       //!< Principal point u [px] (u0); unset: the image centre.
  std::optional<double> v0;       //!< Principal point v [px] (v0); unset: the image centre.
  unsigned int imageWidth = 752;  //!< Image width [px], in [1, 100000] (image_w).
  unsigned int imageHeight = 480; //!< Image height [px], in [1, 100000] (image_h).
  double boundWidth = 557.0;      //!< Width of the centred image bound [px], in (0, image_w] (bound_w).
  double boundHeight = 336.0;     //!< Height of the centred image bound [px], in (0, image_h] (bound_h).
  double tiltDeg = 0.0;           //!< Camera tilt about the body y axis [deg], in [-89, 89] (camera_tilt_deg).
  double offsetX = 0.1;           //!< Camera position along the body x axis [m] (camera_x).
  double pixelNoise = 0.0;        //!< Pixel noise std [px], >= 0 (pixel_noise).
  double rangeNoise = 0.0;        //!< Relative range noise std, in [0, 1] (range_noise).
  double dropout = 0.0;           //!< Fraction of lost measurements, in [0, 0.99] (dropout).
  unsigned int dropoutBurst = 1;  //!< Mean dropout burst length [steps], in [1, 100000] (dropout_burst).
  unsigned int latencySteps = 0;  //!< Measurement latency [control steps], in [0, 1000] (latency_steps).
  double tagSize = 1.0;           //!< AprilTag side of image-in-the-loop runs [m], > 0 (tag_size).
  vpTagDetection tagDetection = TAG_DETECTION_ROI; //!< AprilTag detection mode (tag_detection).

  //! u0, or the image centre when unset.
  double principalU() const { return u0 ? *u0 : 0.5 * imageWidth; }
  //! v0, or the image centre when unset.
  double principalV() const { return v0 ? *v0 : 0.5 * imageHeight; }
  //! Intrinsics (fx, fy, principalU(), principalV()), no distortion.
  vpCameraParameters cameraParameters() const { return vpCameraParameters(fx, fy, principalU(), principalV()); }
  //! \exception vpException::badValue naming the field and its allowed range (the bound must fit in the image).
  void validate() const;
};

/*!
  \struct vpSimulatedTargetOptions
  \ingroup group_quadrotor
  \brief Target motion of a vpQuadrotorScenario (vpSimulatedTarget).
*/
struct VISPNMPC_EXPORT vpSimulatedTargetOptions
{
  //! Kind of motion.
  enum vpMotion
  {
    MOTION_STATIONARY, //!< fixed at (x, y, z) (vpSimulatedTarget::stationary)
    MOTION_S_PATH,     //!< S path from (x, y, z) (vpSimulatedTarget::sPath)
    MOTION_GATE        //!< back and forth about (x, y, z) along headingDeg (vpSimulatedTarget::gate)
  };
  vpMotion motion = MOTION_STATIONARY; //!< Kind of motion (set by the scenario preset).
  double x = 20.0;                     //!< Initial / centre position x in W [m] (target_x).
  double y = 0.0;                      //!< Initial / centre position y in W [m] (target_y).
  double z = 1.0;                      //!< Initial / centre position z in W [m] (target_z).
  double speed = 0.0;                  //!< S path forward speed / gate peak speed [m/s], in [0, 50] (target_speed).
  double amplitude = 3.0;              //!< S path lateral / gate amplitude [m], > 0 (target_amplitude).
  double period = 4.0;                 //!< S path period [s], > 0 (target_period).
  double headingDeg = 0.0; //!< Gate oscillation direction [deg], 0 = along x, in [-360, 360] (target_heading_deg).
  double ramp = 1.0;       //!< Seconds to reach the full speed (smoothstep), in [0, 3600] (target_ramp).
  //! \exception vpException::badValue naming the field and its allowed range.
  void validate() const;
};

/*!
  \struct vpQuadrotorScenarioOptions
  \ingroup group_quadrotor
  \brief Everything a vpQuadrotorScenario flies: its name, simulation, camera and target options. The presets of
  doc/simulator.md are functions filling them.

  \code
  vpQuadrotorScenarioOptions o = vpQuadrotorScenarioOptions::preset("moving");
  o.camera.pixelNoise = 1.0;
  vpQuadrotorScenario sc(o);
  \endcode
*/
struct VISPNMPC_EXPORT vpQuadrotorScenarioOptions
{
  std::string name = "stationary";         //!< Scenario name (written to metrics.json).
  vpQuadrotorSimulationOptions simulation; //!< Vehicle start, r*, sensors, duration, limits, room.
  vpCameraSensorModelOptions camera;       //!< Intrinsics, image bound, mounting, measurement noise, latency.
  vpSimulatedTargetOptions target;         //!< The target's path.

  //! Validates the three parts. \exception vpException::badValue naming the offending field.
  void validate() const;

  //! Target fixed at (20, 0, 1), vehicle at (0, 0, 1), r* = 2 m, 15 s (the defaults).
  static vpQuadrotorScenarioOptions stationary();
  //! S path from (3, 0, 1) at 3.6 m/s forward, amplitude 3 m, period 4 s; camera 3 m behind; r* = 3 m, 20 s.
  static vpQuadrotorScenarioOptions moving();
  //! Gate about (4, 0, 1) along x, amplitude 1.5 m, peak 2 m/s; r* = 2 m, 20 s, 0.5 m tag.
  static vpQuadrotorScenarioOptions gate();
  //! Indoor test in a 5 x 4.3 x 3 m room with a D435i-like 1280 x 640 camera and sensor imperfections.
  static vpQuadrotorScenarioOptions experiment();
  /*!
    The preset \e name: stationary, moving, gate or experiment.
    \exception vpException::badValue for another name.
  */
  static vpQuadrotorScenarioOptions preset(const std::string &name);
};

#endif
