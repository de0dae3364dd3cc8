/*
 * Adapter: vpServoNMPC behind the vpQuadrotorController interface of the scenario runner (Monte-Carlo program).
 * GPL-2.0-or-later.
 */
#ifndef MC_NMPC_CONTROLLER_H
#define MC_NMPC_CONTROLLER_H

#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/quadrotor/vpQuadrotorController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

/*!
  \class mcNmpcController
  \brief Flies vpServoNMPC in a vpQuadrotorScenario: configures the task from the scenario (intrinsics, image
  bound, extrinsics from the simulated camera's bMc, r*, t_c,min, constraint and visibility choices) and maps an
  observation to computeControlLaw() (fresh measurement) or to the outage variant (no measurement).

  The desired relative position is \f$p^* = (r^* + p_{BC,x}, 0, 0)\f$ in world-aligned axes: the camera then sits
  r* behind the target on the x_W axis, which is the direction every scenario of DESIGN.md section 6 flies.
  lastSolveOk() is false when the task fell back to the previous plan, hovered, or threw.

  \code
  vpQuadrotorScenario sc("stationary");
  mcNmpcController nmpc(sc);
  std::vector<vpFlightRecord> log = sc.run(nmpc);
  \endcode
*/
class mcNmpcController : public vpQuadrotorController
{
public:
  /*!
    Configures the task from \e sc; throws vpException on an invalid configuration.
    \param sc : scenario.
    \param maxSolveTime : wall-time cap of one solve [s]; <= 0 keeps only the iteration cap (deterministic results).
  */
  explicit mcNmpcController(const vpQuadrotorScenario &sc, double maxSolveTime = 0.0);

  //! [c, wx, wy, wz]; throws vpException on a non-finite observation (the task keeps its state).
  vpColVector computeCommand(const vpQuadrotorObservation &obs, double t) override;
  bool lastSolveOk() const override { return m_ok; }
  std::string name() const override { return "nmpc"; }
  void reset() override;

  //! The wrapped task (read-only: summaries, predictions).
  const vpServoNMPC &task() const { return m_task; }

private:
  static vpServoNMPCConfig makeConfig(const vpQuadrotorScenario &sc, double maxSolveTime);
  vpServoNMPC m_task;
  bool m_ok = false;
};

#endif
