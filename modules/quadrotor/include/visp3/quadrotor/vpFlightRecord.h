/*
 * One row of a flight log: truth, target, measurement and command at one control step.
 */
#ifndef VP_FLIGHT_RECORD_H
#define VP_FLIGHT_RECORD_H

#include <iosfwd>
#include <string>
#include <vector>

#include <visp3/core/vpConfig.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpFlightRecord
  \ingroup group_quadrotor
  \brief One control step of a simulated flight (one row of log.csv).

  Plain values so that a log can be written, read back and synthesised in tests. "True" values come from the
  noise-free projection of the true target with the true pose; "meas" values are what the controller received.

  \code
  std::vector<vpFlightRecord> log = scenario.run(controller);
  std::ofstream f("log.csv");
  vpFlightRecord::writeCsv(f, log);
  \endcode
*/
class VISPNMPC_EXPORT vpFlightRecord
{
public:
  double t = 0.0;                  //!< Control time [s].
  double p[3] = {0, 0, 0};         //!< Vehicle position p_W [m].
  double v[3] = {0, 0, 0};         //!< Vehicle velocity v_W [m/s].
  double q[4] = {0, 0, 0, 1};      //!< Attitude q_WB (x, y, z, w).
  double rpy[3] = {0, 0, 0};       //!< Roll, pitch, yaw (ZYX) [rad].
  double w[3] = {0, 0, 0};         //!< Body rates [rad/s].
  double thrust = 0.0;             //!< Actual collective thrust [m/s^2].
  double target[3] = {0, 0, 0};    //!< Target position [m].
  double targetVel[3] = {0, 0, 0}; //!< Target velocity [m/s].
  bool trueInFront = false;        //!< True target in front of the camera.
  double trueU = 0.0;              //!< True target pixel column [px].
  double trueV = 0.0;              //!< True target pixel row [px].
  double trueRange = 0.0;          //!< True camera-to-target range [m].
  bool measValid = false;          //!< Controller received a valid measurement.
  double measU = 0.0;              //!< Measured pixel column [px].
  double measV = 0.0;              //!< Measured pixel row [px].
  double measRange = 0.0;          //!< Measured range [m].
  double cmd[4] = {0, 0, 0, 0};    //!< Command [c, wx, wy, wz] as returned by the controller.
  double solveMs = 0.0;            //!< Wall time of computeCommand() [ms].
  bool solveOk = false;            //!< Controller's lastSolveOk().
  bool solverFallback = false;     //!< Controller's lastSolveUsedFallback().
  bool controllerThrew = false;    //!< The controller threw a vpException this step (hover was applied instead).

  //! Speed |v_W| [m/s].
  double speed() const;
  //! Speed relative to the target |v_W - v_T| [m/s].
  double relativeSpeed() const;

  //! Column names of the CSV header, in order.
  static std::vector<std::string> csvColumns();
  //! Writes the header line and one line per record (10 significant digits).
  static void writeCsv(std::ostream &os, const std::vector<vpFlightRecord> &log);
};

#endif
