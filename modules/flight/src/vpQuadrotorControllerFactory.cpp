/*
 * ViSP-NMPC: the one place that builds the simulator's controllers by name. GPL-2.0-or-later.
 */
#include <visp3/flight/vpQuadrotorControllerFactory.h>

#include <cmath>

#include <visp3/core/vpException.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/quadrotor/vpQuadrotorIbvsController.h>

void vpQuadrotorControllerOptions::validate() const
{
  ibvs.validate();
  ibvsEst.validate();
  follow.validate();
  nmpc.validate();
  if (nmpcActuationDelay && !(*nmpcActuationDelay >= 0.0 && *nmpcActuationDelay <= 1.0))
    throw vpException(vpException::badValue,
                      "bad value %.17g for vpQuadrotorControllerOptions::nmpcActuationDelay (parameter "
                      "'nmpc_actuation_delay'): allowed [0, 1]",
                      *nmpcActuationDelay);
}

void vpQuadrotorControllerOptions::validate(const vpQuadrotorScenario &sc) const
{
  validate();
  vpQuadrotorNMPCController::makeConfig(sc, nmpc, nmpcActuationDelay); // the checks against the scenario
}

std::vector<std::string> vpQuadrotorControllerFactory::names()
{
  return {"nmpc", "ibvs", "ibvs-est", "follow"};
}

std::unique_ptr<vpQuadrotorController> vpQuadrotorControllerFactory::create(const std::string &name,
                                                                            const vpQuadrotorScenario &sc,
                                                                            const vpQuadrotorControllerOptions &o)
{
  sc.validate();
  o.validate(sc);
  if (name == "ibvs") {
    vpQuadrotorIbvsGains g = sc.ibvsGains(o.ibvs);
    if (!o.ibvsUseSharedTargetVelocity)
      g.useTargetVelocity = false;
    return std::make_unique<vpQuadrotorIbvsController>(sc.makeCamera().get_bMc(), sc.rStar(), g);
  }
  if (name == "nmpc") {
    return std::make_unique<vpQuadrotorNMPCController>(
        sc, vpQuadrotorNMPCController::makeConfig(sc, o.nmpc, o.nmpcActuationDelay));
  }
  if (name == "ibvs-est") {
    return std::make_unique<vpQuadrotorIbvsEstController>(
        sc, o.ibvsEst, vpQuadrotorNMPCController::makeEstimatorConfig(sc, o.nmpc, o.nmpcActuationDelay));
  }
  if (name == "follow") {
    return std::make_unique<vpQuadrotorFollowController>(
        sc, o.follow, vpQuadrotorNMPCController::makeEstimatorConfig(sc, o.nmpc, o.nmpcActuationDelay));
  }
  throw vpException(vpException::badValue, "unknown controller '%s' (expected nmpc, ibvs, ibvs-est or follow)",
                    name.c_str());
}
