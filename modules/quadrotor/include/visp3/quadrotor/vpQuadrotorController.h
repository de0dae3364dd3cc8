/*
 * Interface of a controller flying the simulated quadrotor.
 */
#ifndef VP_QUADROTOR_CONTROLLER_H
#define VP_QUADROTOR_CONTROLLER_H

#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/quadrotor/vpQuadrotorObservation.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpQuadrotorController
  \ingroup group_quadrotor
  \brief Abstract controller of the scenario runner: observation in, [c, wx, wy, wz] out.

  The command is the mass-normalised collective thrust \f$c\f$ [m/s^2] along \f$+z_B\f$ and the body rates
  \f$\omega_B\f$ [rad/s], exactly the input of vpQuadrotorSimulator::step() and of the NMPC model (\ref design
  "doc/design.md"). computeCommand() is called once per control period; its wall time is recorded as the solve time.

  \code
  class MyController : public vpQuadrotorController {
  public:
    vpColVector computeCommand(const vpQuadrotorObservation &obs, double t) override {
      vpColVector u(4, 0.0); u[0] = vpStandardGravity; return u; // hover
    }
    bool lastSolveOk() const override { return true; }
    std::string name() const override { return "hover"; }
  };
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorController
{
public:
  virtual ~vpQuadrotorController() = default;

  /*!
    Command for the next control period.
    \param obs : measurement of this step (see vpQuadrotorObservation).
    \param t : control time [s].
    \return [c, wx, wy, wz] (4).
  */
  virtual vpColVector computeCommand(const vpQuadrotorObservation &obs, double t) = 0;

  //! Whether the last computeCommand() succeeded (solver converged / produced a usable command).
  virtual bool lastSolveOk() const = 0;
  //! True when the last command's solve was finished by a fallback solver (default false; vpServoNMPC: the
  //! ceres::Solve() reference after a failed stage-wise step).
  virtual bool lastSolveUsedFallback() const { return false; }

  //! Short name written to metrics.json ("ibvs", "nmpc", ...).
  virtual std::string name() const = 0;

  //! Forget all internal memory (called before a flight). Default: nothing.
  virtual void reset() {}
};

#endif
