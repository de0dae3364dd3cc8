/*
 * Adapter: vpServoNMPC behind the vpQuadrotorController interface. GPL-2.0-or-later.
 */
#include "mcNmpcController.h"

#include <visp3/core/vpException.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>

vpServoNMPCConfig mcNmpcController::makeConfig(const vpQuadrotorScenario &sc, double maxSolveTime)
{
  vpServoNMPCConfig cfg;
  // A wall-time cap makes the plan depend on the machine load (and so on the number of worker threads).
  cfg.maxSolveTime = maxSolveTime > 0 ? maxSolveTime : 1e3;
  cfg.dt = sc.dt();
  cfg.cam = sc.cameraParameters();
  const double u0 = sc.get("u0"), v0 = sc.get("v0");
  cfg.boundUMin = u0 - 0.5 * sc.get("bound_w");
  cfg.boundUMax = u0 + 0.5 * sc.get("bound_w");
  cfg.boundVMin = v0 - 0.5 * sc.get("bound_h");
  cfg.boundVMax = v0 + 0.5 * sc.get("bound_h");
  const vpHomogeneousMatrix bMc = sc.makeCamera().get_bMc();
  cfg.p_BC = vpColVector(bMc.getTranslationVector());
  cfg.R_BC = bMc.getRotationMatrix();
  const double rStar = sc.get("r_star");
  cfg.desiredRelativePosition = vpColVector({rStar + cfg.p_BC[0], 0.0, 0.0});
  cfg.tcMin = sc.get("tc_min");
  cfg.distanceMin = rStar;
  const std::string c = sc.getChoice("constraint");
  cfg.constraint = c == "ttc"        ? vpServoNMPCConfig::CONSTRAINT_TTC
                   : c == "distance" ? vpServoNMPCConfig::CONSTRAINT_DISTANCE
                                     : vpServoNMPCConfig::CONSTRAINT_NONE;
  const std::string v = sc.getChoice("visibility");
  cfg.visibility = v == "actual"    ? vpServoNMPCConfig::VISIBILITY_ACTUAL
                   : v == "virtual" ? vpServoNMPCConfig::VISIBILITY_VIRTUAL
                                    : vpServoNMPCConfig::VISIBILITY_OFF;
  // The truth simulator saturates the thrust to [0, 25]; keep the NMPC's own (tighter) default limits.
  cfg.tuneAllocator = false; // process-wide mallopt: not from worker threads
  return cfg;
}

mcNmpcController::mcNmpcController(const vpQuadrotorScenario &sc, double maxSolveTime)
    : m_task(makeConfig(sc, maxSolveTime))
{
}

void mcNmpcController::reset()
{
  m_task.reset();
  m_task.resetTargetVelocity();
  m_ok = false;
}

vpColVector mcNmpcController::computeCommand(const vpQuadrotorObservation &obs, double)
{
  m_ok = false;
  if (obs.targetVelocityKnown)
    m_task.setTargetVelocity(obs.targetVelocity_W);
  vpColVector u;
  if (obs.measurementValid) {
    vpFeatureSphereSO3 s;
    s.buildFrom(obs.bearing, obs.range);
    u = m_task.computeControlLaw(s, obs.v_W, obs.q_WB);
  } else {
    u = m_task.computeControlLaw(obs.v_W, obs.q_WB);
  }
  const vpServoNMPCSummary::vpStatus st = m_task.getLastSolveStatus();
  m_ok = obs.measurementValid && st != vpServoNMPCSummary::STATUS_FALLBACK && st != vpServoNMPCSummary::STATUS_HOVER;
  return u;
}
