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
  if (!std::isfinite(nmpcMaxSolveTime) || nmpcMaxSolveTime < 0.0)
    throw vpException(vpException::badValue,
                      "vpQuadrotorControllerOptions: nmpcMaxSolveTime must be finite and >= 0 (0: the default), got %g",
                      nmpcMaxSolveTime);
  ibvs.validate();
  nmpc.validate();
  estimator.validate();
}

void vpQuadrotorControllerOptions::validate(const vpQuadrotorScenario &sc) const
{
  validate();
  nmpc.validate(sc.rStar());
}

std::vector<std::string> vpQuadrotorControllerFactory::names()
{
  return {"nmpc", "ibvs"};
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
    vpServoNMPCConfig cfg = vpQuadrotorNMPCController::makeConfig(sc, o.nmpc);
    if (o.nmpcMaxSolveTime > 0.0)
      cfg.maxSolveTime = o.nmpcMaxSolveTime;
    return std::make_unique<vpQuadrotorNMPCController>(sc, cfg, o.nmpc, o.estimator);
  }
  throw vpException(vpException::badValue, "unknown controller '%s' (expected nmpc or ibvs)", name.c_str());
}
