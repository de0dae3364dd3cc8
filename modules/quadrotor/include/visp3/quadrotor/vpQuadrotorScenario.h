/*
 * A named flight scenario (target motion, vehicle start, camera, sensor imperfections) and its closed loop.
 */
#ifndef VP_QUADROTOR_SCENARIO_H
#define VP_QUADROTOR_SCENARIO_H

#include <functional>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/quadrotor/vpCameraSensorModel.h>
#include <visp3/quadrotor/vpFlightMetrics.h>
#include <visp3/quadrotor/vpFlightRecord.h>
#include <visp3/quadrotor/vpQuadrotorController.h>
#include <visp3/quadrotor/vpQuadrotorIbvsGains.h>
#include <visp3/quadrotor/vpQuadrotorParameters.h>
#include <visp3/quadrotor/vpQuadrotorScenarioOptions.h>
#include <visp3/quadrotor/vpQuadrotorState.h>
#include <visp3/quadrotor/vpSimulatedTarget.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpQuadrotorScenario
  \ingroup group_quadrotor
  \brief One of the scenarios of doc/simulator.md ("stationary", "moving", "gate", "experiment"), described by typed
  options (vpQuadrotorScenarioOptions: vpQuadrotorSimulationOptions, vpCameraSensorModelOptions,
  vpSimulatedTargetOptions; the presets are vpQuadrotorScenarioOptions::preset()), and the closed loop that flies it
  with a vpQuadrotorController.

  The controllers' own options (vpQuadrotorIbvsGains, and in the flight module the NMPC and target-estimator
  options) are not part of the scenario; the vehicle limits both controllers respect (rateXYMax, rateZMax,
  thrustMax) and r* are. Programs map their <tt>--set name=value</tt> parameters onto these fields in one table
  (common/, vpFlightParameters).

  Closed loop, for k = 0 .. round(duration/dt) - 1, t = k dt: measure the target (vpCameraSensorModel::measure())
  and the state (optional Gaussian noise), call the controller (wall time recorded), log one vpFlightRecord, hold
  the command for dt in vpQuadrotorSimulator. A non-finite command is counted in the log and replaced by hover for
  the simulation; a controller exception is caught and also replaced by hover (solveOk = false).

  \code
  vpQuadrotorScenarioOptions o = vpQuadrotorScenarioOptions::stationary();
  o.simulation.duration = 5.0;
  vpQuadrotorScenario sc(o);
  vpQuadrotorIbvsController ibvs(sc.makeCamera().get_bMc(), sc.rStar(), sc.ibvsGains());
  std::vector<vpFlightRecord> log = sc.run(ibvs);
  vpFlightMetrics m = sc.metrics(log);
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorScenario
{
public:
  /*!
    The preset \p name (vpQuadrotorScenarioOptions::preset()).
    \exception vpException::badValue if \p name is not stationary, moving, gate or experiment.
  */
  explicit vpQuadrotorScenario(const std::string &name = "stationary");
  /*!
    The scenario \p options (validated).
    \exception vpException::badValue naming the offending field.
  */
  explicit vpQuadrotorScenario(const vpQuadrotorScenarioOptions &options);

  //! The options.
  const vpQuadrotorScenarioOptions &options() const { return m_options; }
  //! The options, to change (validated by validate(), run() and the controllers built from the scenario).
  vpQuadrotorScenarioOptions &options() { return m_options; }
  //! Scenario name.
  const std::string &getName() const { return m_options.name; }

  //! vpQuadrotorScenarioOptions::validate(). \exception vpException::badValue naming the offending field.
  void validate() const { m_options.validate(); }

  //! Intrinsics from fx, fy, u0, v0 (u0, v0 unset: the image centre).
  vpCameraParameters cameraParameters() const { return m_options.camera.cameraParameters(); }
  //! Camera with extrinsics, noise, dropout, latency and seed of the scenario.
  vpCameraSensorModel makeCamera() const;
  //! Target motion of the scenario.
  vpSimulatedTarget makeTarget() const;
  //! Vehicle start state (level, hover thrust, start velocity).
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
  /*!
    Gains of the IBVS baseline: \e gains with the scenario's vehicle limits (rateXYMax, rateZMax, thrustMax), its
    shareTargetVelocity switch and the vehicle's gravity.
  */
  vpQuadrotorIbvsGains ibvsGains(const vpQuadrotorIbvsGains &gains = vpQuadrotorIbvsGains()) const;
  //! Control period [s].
  double dt() const { return m_options.simulation.dt; }
  //! Desired camera-to-target range r* [m].
  double rStar() const { return m_options.simulation.rStar; }

  //! Flies the scenario with \p controller (reset first) and returns one record per control step.
  std::vector<vpFlightRecord> run(vpQuadrotorController &controller) const;

  /*!
    A replacement for the point camera's measurement model (vpCameraSensorModel), called once per control step with
    the true body pose \f$ {}^W M_B \f$, the true target position \f$ p_T \f$ (world axes; argument \e p_W) and the
    time; e.g. image-in-the-loop detection of an AprilTag (vpAprilTagMeasurement). The returned measurement is given
    to the controller; the log's true pixel and range still come from the noise-free projection.
  */
  using vpMeasurementSource =
      std::function<vpCameraMeasurement(const vpHomogeneousMatrix &wMb, const vpColVector &p_W, double t)>;

  /*!
    Same as run(vpQuadrotorController &) with the target measured by \e source instead of the point camera's
    noise and dropout model (which is then not applied); the source's measurements are delayed by latencySteps
    control steps, as the point camera's are (none before the first has arrived).
  */
  std::vector<vpFlightRecord> run(vpQuadrotorController &controller, const vpMeasurementSource &source) const;
  //! Metrics of a log of this scenario (r*, image size and bound of the scenario).
  vpFlightMetrics metrics(const std::vector<vpFlightRecord> &log) const;

private:
  vpQuadrotorScenarioOptions m_options;
  vpQuadrotorParameters m_vehicle;
};

#endif
