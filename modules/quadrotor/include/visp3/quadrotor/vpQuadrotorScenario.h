/*
 * A named flight scenario (target motion, vehicle start, camera, sensor imperfections) and its closed loop.
 */
#ifndef VP_QUADROTOR_SCENARIO_H
#define VP_QUADROTOR_SCENARIO_H

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/quadrotor/vpFlightMetrics.h>
#include <visp3/quadrotor/vpFlightRecord.h>
#include <visp3/quadrotor/vpQuadrotorController.h>
#include <visp3/quadrotor/vpQuadrotorIbvsGains.h>
#include <visp3/quadrotor/vpQuadrotorParameters.h>
#include <visp3/quadrotor/vpQuadrotorState.h>
#include <visp3/quadrotor/vpSimulatedCamera.h>
#include <visp3/quadrotor/vpSimulatedTarget.h>

/*!
  \class vpQuadrotorScenario
  \ingroup group_quadrotor
  \brief One of the scenarios of doc/simulator.md ("stationary", "moving", "gate", "experiment") with every parameter
  overridable by name, and the closed loop that flies it with a vpQuadrotorController.

  Parameter names (doc/simulator.md lists defaults and meaning): target_x target_y target_z, start_x start_y
  start_z start_yaw_deg, r_star, tc_min, target_speed (S path forward speed / gate peak speed), target_amplitude,
  target_period, target_heading_deg (direction of the gate's oscillation, 0 = along x), target_ramp (seconds to
  reach the full target speed), tag_size (AprilTag side, m), room_x_min .. room_z_max (the walls of a room, unset:
  none; counted in vpFlightMetrics::roomViolations), fx fy u0 v0 image_w image_h bound_w bound_h camera_tilt_deg
  camera_x, pixel_noise range_noise
  dropout dropout_burst latency_steps seed velocity_noise attitude_noise_deg, duration dt share_target_velocity,
  the IBVS baseline gains ibvs_lambda0 ibvs_lambda_inf ibvs_lambda_slope ibvs_ki ibvs_kv ibvs_katt ibvs_max_speed
  ibvs_max_tilt_deg ibvs_motion_comp (unset: vpQuadrotorIbvsGains defaults), and the NMPC options constraint =
  ttc|distance|none, visibility = actual|virtual|off, nmpc_shooting = single|multiple, nmpc_horizon,
  nmpc_motion_comp, nmpc_max_iterations, nmpc_visibility_weight (unset: vpServoNMPCConfig's default),
  nmpc_actuation_delay (unset: 1 / K_p of the vehicle's body-rate loop, see vpServoNMPCConfig::actuationDelay),
  nmpc_disturbance_tau (default 1 s, 0 = off: vpServoNMPCConfig::disturbanceTimeConstant),
  nmpc_target_model = estimator|lowpass with the estimator's est_tau, est_sigma_a, est_sigma_a_quiet (see
  vpQuadrotorNMPCController), and the vehicle limits both controllers respect: rate_xy_max, rate_z_max (body rates,
  rad/s), thrust_max (m/s^2), r_min (safety distance of constraint = distance, below r_star). u0 and v0 default to
  the image centre.

  Closed loop, for k = 0 .. round(duration/dt) - 1, t = k dt: measure the target (vpSimulatedCamera::measure())
  and the state (optional Gaussian noise), call the controller (wall time recorded), log one vpFlightRecord, hold
  the command for dt in vpQuadrotorSimulator. A non-finite command is counted in the log and replaced by hover for
  the simulation; a controller exception is caught and also replaced by hover (solveOk = false).

  \code
  vpQuadrotorScenario sc("stationary");
  sc.set("duration", "5");
  vpQuadrotorIbvsController ibvs(sc.makeCamera().get_bMc(), sc.get("r_star"));
  std::vector<vpFlightRecord> log = sc.run(ibvs);
  vpFlightMetrics m = sc.metrics(log);
  \endcode
*/
class VISP_EXPORT vpQuadrotorScenario
{
public:
  /*!
    Defaults of the named scenario.
    \exception vpException::badValue if \p name is not stationary, moving, gate or experiment.
  */
  explicit vpQuadrotorScenario(const std::string &name = "stationary");

  /*!
    Sets parameter \p name from its text \p value.
    \exception vpException::badValue naming the parameter if it is unknown or the value is not acceptable
    (not a number, non-finite, out of range, not an integer where one is needed, not one of the choices).
    On error the scenario is unchanged.
  */
  void set(const std::string &name, const std::string &value);

  //! Numeric value of \p name (u0, v0 resolved to the image centre). \exception vpException::badValue if unknown.
  double get(const std::string &name) const;
  //! Value of a choice parameter (constraint, visibility). \exception vpException::badValue if unknown.
  std::string getChoice(const std::string &name) const;
  //! True for a choice (string-valued) parameter such as \c constraint, false for a numeric one or an unknown name.
  bool isChoice(const std::string &name) const { return m_choice.count(name) > 0; }
  //! Scenario name.
  const std::string &getName() const { return m_name; }
  //! Every parameter name, numeric ones first, in a fixed order.
  static std::vector<std::string> parameterNames();
  //! (name, value as text) of every parameter, effective values ("null" for an unset optional one: the room).
  std::vector<std::pair<std::string, std::string>> effectiveParameters() const;

  /*!
    Checks the cross-parameter consistency (bound inside the image).
    \exception vpException::badValue naming the offending parameter.
  */
  void validate() const;

  //! Intrinsics from fx, fy, u0, v0.
  vpCameraParameters cameraParameters() const;
  //! Camera with extrinsics, noise, dropout, latency and seed of the scenario.
  vpSimulatedCamera makeCamera() const;
  //! Target motion of the scenario.
  vpSimulatedTarget makeTarget() const;
  //! Vehicle start state (at rest, level, hover thrust).
  vpQuadrotorState startState() const;
  //! Physical parameters of the vehicle (the documented defaults).
  vpQuadrotorParameters vehicleParameters() const { return m_vehicle; }
  /*!
    Replaces the truth model's vehicle parameters (model-mismatch studies: mass, drag, thrust gain); the
    controllers are not told. Throws vpException if \e p is invalid (the scenario is then unchanged).
  */
  void setVehicleParameters(const vpQuadrotorParameters &p)
  {
    p.validate();
    m_vehicle = p;
  }
  //! Gains of the IBVS baseline: vpQuadrotorIbvsGains defaults overridden by the ibvs_* parameters that were set.
  vpQuadrotorIbvsGains ibvsGains() const;
  //! Control period [s].
  double dt() const { return get("dt"); }

  //! Flies the scenario with \p controller (reset first) and returns one record per control step.
  std::vector<vpFlightRecord> run(vpQuadrotorController &controller) const;

  /*!
    A replacement for the point camera's measurement model, called once per control step with the true body pose
    \f$ {}^W M_B \f$, the true target position \f$ p_W \f$ and the time; e.g. image-in-the-loop detection of an
    AprilTag (vpAprilTagMeasurement). The returned measurement is given to the controller; the log's true pixel and
    range still come from the noise-free projection.
  */
  using vpMeasurementSource =
      std::function<vpCameraMeasurement(const vpHomogeneousMatrix &wMb, const vpColVector &p_W, double t)>;

  /*!
    Same as run(vpQuadrotorController &) with the target measured by \e source instead of the point camera's
    noise and dropout model (which is then not applied); the source's measurements are delayed by latency_steps
    control steps, as the point camera's are (none before the first has arrived).
  */
  std::vector<vpFlightRecord> run(vpQuadrotorController &controller, const vpMeasurementSource &source) const;
  //! Metrics of a log of this scenario (r*, image size and bound of the scenario).
  vpFlightMetrics metrics(const std::vector<vpFlightRecord> &log) const;

private:
  std::string m_name;
  std::map<std::string, double> m_num;
  std::map<std::string, std::string> m_choice;
  vpQuadrotorParameters m_vehicle;
};

#endif
