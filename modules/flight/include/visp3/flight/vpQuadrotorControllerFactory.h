/*
 * ViSP-NMPC: the one place that builds the simulator's controllers by name. GPL-2.0-or-later.
 */
#ifndef VP_QUADROTOR_CONTROLLER_FACTORY_H
#define VP_QUADROTOR_CONTROLLER_FACTORY_H

#include <memory>
#include <string>
#include <vector>

#include <optional>

#include <visp3/flight/vpQuadrotorFollowController.h>
#include <visp3/flight/vpQuadrotorIbvsEstController.h>
#include <visp3/nmpc/vpServoNMPCTracking.h>
#include <visp3/quadrotor/vpQuadrotorController.h>
#include <visp3/quadrotor/vpQuadrotorIbvsGains.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>
#include <visp3/vispnmpc_config.h>

/*!
  \struct vpQuadrotorControllerOptions
  \ingroup group_flight
  \brief The options of the controllers vpQuadrotorControllerFactory builds from a scenario: the baselines' gains
  and the NMPC's configuration (its estimator's also configures the estimator of the "ibvs-est" and "follow"
  baselines). The defaults are the documented configuration of each controller.
*/
struct VISPNMPC_EXPORT vpQuadrotorControllerOptions
{
  //! IBVS baseline gains (ibvs_* parameters); its limits, shared-velocity switch and gravity come from the
  //! scenario (vpQuadrotorScenario::ibvsGains()).
  vpQuadrotorIbvsGains ibvs;
  //! The NMPC's task, estimator and coupling (nmpc_*, est_*, constraint, visibility, tc_min, r_min parameters): the
  //! library's defaults, to which vpQuadrotorNMPCController::makeConfig() adds the scenario's vehicle and camera.
  vpServoNMPCTrackingConfig nmpc;
  //! NMPC actuation delay [s], in [0, 1] (nmpc_actuation_delay); unset: the lag of the vehicle's body-rate loop.
  std::optional<double> nmpcActuationDelay;
  //! The IBVS baseline adds the shared target velocity of \c share_target_velocity = 1 to its command (true) or
  //! keeps estimating the target motion from the image-error drift (false, its documented default configuration:
  //! adding it on top degrades it, doc/robustness.md).
  bool ibvsUseSharedTargetVelocity = true;
  //! Gains of the IBVS fed the NMPC's target estimate, "ibvs-est" (ibvs_est_* parameters).
  vpQuadrotorIbvsEstOptions ibvsEst;
  //! Gains of the cascaded follow controller, "follow" (follow_* parameters).
  vpQuadrotorFollowOptions follow;
  /*!
    Throws vpException::badValue naming the field if an option is out of range; with a scenario, also the checks
    against it (the safety distance below r* under CONSTRAINT_DISTANCE).
  */
  void validate() const;
  //! \overload
  void validate(const vpQuadrotorScenario &sc) const;
};

/*!
  \class vpQuadrotorControllerFactory
  \ingroup group_flight
  \brief Builds the controllers behind vpQuadrotorController by name from a vpQuadrotorScenario: "nmpc"
  (vpQuadrotorNMPCController with vpQuadrotorNMPCController::makeConfig() of the options' \c nmpc), "ibvs"
  (vpQuadrotorIbvsController with the scenario's extrinsics, r* and vpQuadrotorScenario::ibvsGains() of the options'
  \c ibvs), and the baselines that get the NMPC's target estimator (vpQuadrotorNMPCController::makeEstimatorConfig()
  of the options' \c nmpc): "ibvs-est" (vpQuadrotorIbvsEstController, the options' \c ibvsEst) and "follow"
  (vpQuadrotorFollowController, the options' \c follow); these two ignore a shared target velocity. Every program
  builds its controllers here (\ref baselines "doc/baselines.md").

  \code
  vpQuadrotorScenario sc("gate");
  std::unique_ptr<vpQuadrotorController> c = vpQuadrotorControllerFactory::create("nmpc", sc);
  std::vector<vpFlightRecord> log = sc.run(*c);
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorControllerFactory
{
public:
  //! The controller names create() accepts: "nmpc", "ibvs", "ibvs-est", "follow".
  static std::vector<std::string> names();
  /*!
    The controller \e name for the scenario \e sc with the options \e o.
    \exception vpException::badValue on an unknown name or invalid options; the scenario's own errors otherwise.
  */
  static std::unique_ptr<vpQuadrotorController>
  create(const std::string &name, const vpQuadrotorScenario &sc,
         const vpQuadrotorControllerOptions &o = vpQuadrotorControllerOptions());
};

#endif
