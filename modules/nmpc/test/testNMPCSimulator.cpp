// vpServoNMPC against the truth simulator (vpQuadrotorSimulator: rate PID, actuator lags, drag): the model's
// short-horizon prediction drifts only a little from the truth, and the closed loop still converges.
#include "../../../apps/nmpc-closed-loop/nmpcClosedLoop.h"
#include "nmpcQuadrotorCamera.h"
#include "nmpcSolverParam.h"

#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/quadrotor/vpQuadrotorSimulator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

class NMPCSimulator : public nmpcSolverTest
{
};
NMPC_INSTANTIATE_SOLVERS(NMPCSimulator);

TEST_P(NMPCSimulator, PredictionDriftsLittleFromTheSimulatorOverHalfASecond)
{
  const vpColVector pT{12.0, 1.0, 1.5};
  vpQuadrotorSimulator sim;
  sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  vpServoNMPC task(nmpcTestConfig(GetParam()));
  task.setDesiredRelativePosition(vpColVector{4.0, 0.0, 0.0});
  // Bring the vehicle into motion first, then compare the plan's prediction with the simulator fed the same plan.
  for (int i = 0; i < 20; ++i)
    sim.step(task.computeControlLaw(nmpcTrueFeature(sim.getState(), pT), sim.getState().v_W, sim.getState().q_WB),
             0.05);
  task.computeControlLaw(nmpcTrueFeature(sim.getState(), pT), sim.getState().v_W, sim.getState().q_WB);
  const vpMatrix U = task.getPredictedInputs();
  double worstV = 0, worstR = 0, worstBearingDeg = 0;
  for (unsigned k = 0; k < 10; ++k) {
    sim.step(U.getRow(k).t(), 0.05);
    const vpQuadrotorState x = sim.getState();
    for (unsigned j = 0; j < 3; ++j)
      worstV = std::max(worstV, std::abs(task.getPlan().velocity(k + 1)[j] - x.v_W[j]));
    const vpColVector c = nmpcCameraPoint(x, pT);
    worstR = std::max(worstR, std::abs(task.getPlan().range(k + 1) - c.frobeniusNorm()));
    const vpColVector n = task.getPlan().feature(k + 1).getBearing();
    worstBearingDeg = std::max(worstBearingDeg,
                               vpMath::deg(std::acos(std::min(1.0, vpColVector::dotProd(n, c / c.frobeniusNorm())))));
  }
  // The simulator adds rate tracking (PID, ~0.05 s), thrust lag and drag the model ignores: the attitude lags the
  // commanded rates, which shows directly in the camera-frame bearing. Bounded, small drift.
  std::cout << "drift over 0.5 s: velocity " << worstV << " m/s, range " << worstR << " m, bearing " << worstBearingDeg
            << " deg" << std::endl;
  // Measured with both solvers: 0.078 m/s, 0.026 m, 2.3 deg; bounds of 10x, 8x and 4x (the model is known to lag).
  EXPECT_LT(worstV, 0.8);
  EXPECT_LT(worstR, 0.2);
  EXPECT_LT(worstBearingDeg, 10.0);
}

TEST_P(NMPCSimulator, ClosedLoopOnTheSimulatorReachesTheDesiredRange)
{
  const vpColVector pT{20.0, 0.0, 1.0};
  vpQuadrotorSimulator sim;
  sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  vpServoNMPC task(nmpcTestConfig(GetParam()));
  task.setDesiredRelativePosition(vpColVector{2.1, 0.0, 0.0}); // camera range 2 m
  double r = 0;
  for (int i = 0; i < 300; ++i) {
    const vpQuadrotorState x = sim.getState();
    const vpColVector u = task.computeControlLaw(nmpcTrueFeature(x, pT), x.v_W, x.q_WB);
    for (unsigned j = 0; j < 4; ++j)
      ASSERT_TRUE(std::isfinite(u[j]));
    sim.step(u, 0.05);
    r = nmpcCameraPoint(sim.getState(), pT).frobeniusNorm();
  }
  EXPECT_NEAR(r, 2.0, 0.1); // 0.1 m: the runner's settling tolerance on |r - r*| after 15 s
}

#if defined(VISPNMPC_HAVE_FLIGHT)
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

// Regression: the exact runner setup of the gate scenario (target oscillating +-1.5 m at 2 m/s peak, r* = 2, start
// 4 m away, 20 s). Before the fix the NMPC climbed while braking, the approaching target passed below it, it pitched
// nose down past 90 deg to keep it in view and stayed inverted (max roll 180 deg, 110 m/s); with only the tilt limit it
// no longer flipped but still climbed until the target left the image (visible 0.09). Truth from the simulator's log.
TEST(NMPCSimulatorRunner, GateScenarioNeverFlipsAndKeepsTheTargetVisible)
{
  const vpQuadrotorScenario sc("gate");
  vpServoNMPCTrackingConfig cfg = vpQuadrotorNMPCController::makeConfig(sc);
  cfg.task.maxSolveTime = 1e3; // the iteration cap alone: the flight does not depend on the machine load
  vpQuadrotorNMPCController ctrl(sc, cfg);
  const std::vector<vpFlightRecord> log = sc.run(ctrl);
  const vpFlightMetrics m = sc.metrics(log);
  double maxTiltDeg = 0, maxAltitudeError = 0;
  for (const vpFlightRecord &r : log) {
    // Tilt from the logged attitude: angle between body z and world z, (R e_z)_z = 1 - 2 (qx^2 + qy^2).
    const double x = r.q[0], y = r.q[1];
    const double zz = 1 - 2 * (x * x + y * y);
    maxTiltDeg = std::max(maxTiltDeg, vpMath::deg(std::acos(std::max(-1.0, std::min(1.0, zz)))));
    maxAltitudeError = std::max(maxAltitudeError, std::abs(r.p[2] - r.target[2]));
  }
  std::cout << "gate: max tilt " << maxTiltDeg << " deg, visible " << m.visibleFraction << ", in bound "
            << m.inBoundFraction << ", max speed " << m.maxSpeed << " m/s, min range " << m.minRange
            << " m, max |z - z_T| " << maxAltitudeError << " m" << std::endl;
  EXPECT_EQ(m.nanCommands, 0);
  // Measured: max tilt 23.5 deg (roll 0), visible 1.000, in bound 0.993, max speed 2.6 m/s, max |z - z_T| 0.11 m,
  // final range error 0.24 m. The bounds are those of the failure (a flip, a climb, a target lost), not of the tuning:
  // 60 deg is past the tilt limit (doc/nmpc.md), 0.98 / 0.9 allow 5 / 24 steps of 240 outside.
  EXPECT_LT(maxTiltDeg, 60.0);
  EXPECT_LT(m.maxRollDeg, 60.0);
  EXPECT_LT(m.maxPitchDeg, 60.0);
  EXPECT_GE(m.visibleFraction, 0.98);
  EXPECT_GE(m.inBoundFraction, 0.9);
  EXPECT_LT(m.maxSpeed, 6.0);        // the target never exceeds 2 m/s
  EXPECT_LT(maxAltitudeError, 1.0);  // no climb over the target
  EXPECT_LT(m.finalRangeError, 1.5); // still following it at the end
}
#endif
