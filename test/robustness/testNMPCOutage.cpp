/*
 * Detection outage behaviour of vpServoNMPC, checked against what its documentation promises:
 * - OUTAGE_REPLAY: the stored plan is played forward in order;
 * - OUTAGE_PROPAGATE: the feature is propagated from the measured velocity and attitude (compared here with the true
 *   geometry of a static target seen by a vehicle flying at constant velocity);
 * - after outageTimeout: a safe hover command that holds altitude and levels the vehicle.
 */
#include "robustnessHelpers.h"

#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>

#include <gtest/gtest.h>

using namespace robust;

namespace {
vpServoNMPCConfig outageConfig(vpServoNMPCConfig::vpOutageMode mode, double timeout)
{
  vpServoNMPCConfig cfg;
  cfg.outageMode = mode;
  cfg.outageTimeout = timeout;
  // No disturbance estimate: these calls jump between unrelated vehicle states, and the hover's thrust is checked
  // exactly (the estimate's effect on the hover is testNMPCDisturbance's).
  cfg.disturbanceTimeConstant = 0;
  return cfg;
}

// One measured solve with the target 6 m ahead, slightly to the left and above.
vpColVector measuredSolve(vpServoNMPC &task, const vpColVector &pT, const vpColVector &pB, const vpColVector &v_W,
                          const vpQuaternionVector &q_WB)
{
  vpColVector n;
  double r;
  trueFeature(pT, pB, q_WB, task.getConfig().p_BC, n, r);
  vpFeatureSphereSO3 s;
  s.buildFrom(n, r);
  return task.computeControlLaw(s, v_W, q_WB);
}
} // namespace

TEST(NMPCOutage, HoverBeforeAnyMeasurement)
{
  vpServoNMPC task(outageConfig(vpServoNMPCConfig::OUTAGE_PROPAGATE, 1.0));
  const vpColVector u = task.computeControlLawWithoutMeasurement(vec(0, 0, 0), attitude(0, 0, 0));
  EXPECT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_HOVER);
  ASSERT_EQ(u.size(), 4u);
  EXPECT_NEAR(u[0], vpStandardGravity, 1e-12); // level: hover thrust
  EXPECT_NEAR(u[1], 0.0, 1e-12);
  EXPECT_NEAR(u[2], 0.0, 1e-12);
  EXPECT_NEAR(u[3], 0.0, 1e-12);
}

TEST(NMPCOutage, ReplayPlaysStoredPlanInOrder)
{
  vpServoNMPC task(outageConfig(vpServoNMPCConfig::OUTAGE_REPLAY, 10.0));
  const vpColVector pT = vec(6, 0.5, 1.3), pB = vec(0, 0, 1), v = vec(0.5, 0, 0);
  const vpQuaternionVector q = attitude(0, 0, 0);
  const vpColVector u0 = measuredSolve(task, pT, pB, v, q);
  const vpMatrix plan = task.getPredictedInputs();
  ASSERT_EQ(plan.getRows(), task.getConfig().horizon);
  for (unsigned j = 0; j < 4; ++j)
    EXPECT_DOUBLE_EQ(u0[j], plan[0][j]);
  // The plan must not be trivial hover, otherwise replaying it proves nothing.
  double spread = 0;
  for (unsigned k = 1; k < plan.getRows(); ++k)
    for (unsigned j = 0; j < 4; ++j)
      spread = std::max(spread, std::abs(plan[k][j] - plan[0][j]));
  ASSERT_GT(spread, 1e-3);
  for (unsigned k = 1; k < plan.getRows(); ++k) {
    const vpColVector u = task.computeControlLawWithoutMeasurement(v, q);
    ASSERT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_OUTAGE_REPLAY) << "step " << k;
    for (unsigned j = 0; j < 4; ++j)
      EXPECT_DOUBLE_EQ(u[j], plan[k][j]) << "step " << k << " input " << j;
    EXPECT_NEAR(task.getLastSolveSummary().outageDuration, k * task.getConfig().dt, 1e-9);
  }
}

TEST(NMPCOutage, PropagatedFeatureFollowsTrueGeometry)
{
  vpServoNMPC task(outageConfig(vpServoNMPCConfig::OUTAGE_PROPAGATE, 10.0));
  const vpColVector pT = vec(6, 0.8, 1.4), v = vec(1.2, -0.3, 0.1);
  vpColVector pB = vec(0, 0, 1);
  const vpQuaternionVector q = attitude(0.05, -0.08, 0.1);
  measuredSolve(task, pT, pB, v, q);
  const double dt = task.getConfig().dt;
  for (int k = 1; k <= 10; ++k) {
    pB += dt * v; // constant velocity: the truth the propagation must reproduce
    const vpColVector u = task.computeControlLawWithoutMeasurement(v, q);
    ASSERT_TRUE(allFinite(u));
    ASSERT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_OUTAGE_PROPAGATED) << "step " << k;
    vpColVector nTrue;
    double rTrue;
    trueFeature(pT, pB, q, task.getConfig().p_BC, nTrue, rTrue);
    const vpNMPCPlan &plan = task.getPlan(); // stage 0: the state the solve started from
    EXPECT_NEAR(plan.range(0), rTrue, 1e-9) << "step " << k;
    const vpColVector n = plan.feature(0).getBearing();
    for (unsigned i = 0; i < 3; ++i)
      EXPECT_NEAR(n[i], nTrue[i], 1e-9) << "step " << k;
    // The propagated state carries the measured attitude and velocity.
    for (unsigned i = 0; i < 3; ++i)
      EXPECT_NEAR(plan.velocity(0)[i], v[i], 1e-12);
  }
}

TEST(NMPCOutage, SafeHoverAfterTimeoutLevelsAndHoldsAltitude)
{
  for (vpServoNMPCConfig::vpOutageMode mode : {vpServoNMPCConfig::OUTAGE_REPLAY, vpServoNMPCConfig::OUTAGE_PROPAGATE}) {
    const double timeout = 0.5;
    vpServoNMPC task(outageConfig(mode, timeout));
    const vpColVector pT = vec(6, 0.5, 1.3), pB = vec(0, 0, 1), v = vec(0.3, 0, 0);
    measuredSolve(task, pT, pB, v, attitude(0, 0, 0));
    const double roll = 0.35, pitch = -0.2;
    const vpQuaternionVector qTilted = attitude(roll, pitch, 0.3);
    const double dt = task.getConfig().dt;
    const int before = static_cast<int>(std::floor(timeout / dt + 1e-9));
    for (int k = 1; k <= before; ++k) {
      task.computeControlLawWithoutMeasurement(v, qTilted);
      EXPECT_NE(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_HOVER) << "step " << k;
    }
    for (int k = 0; k < 5; ++k) {
      const vpColVector u = task.computeControlLawWithoutMeasurement(v, qTilted);
      ASSERT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_HOVER);
      ASSERT_TRUE(allFinite(u));
      // Altitude: the vertical component of the thrust balances gravity.
      const vpRotationMatrix R(qTilted);
      EXPECT_NEAR(u[0] * R[2][2], vpStandardGravity, 1e-9);
      // Levelling: integrating the commanded body rates a short time reduces the tilt of the body z axis.
      vpColVector w = vec(u[1], u[2], u[3]);
      const vpRotationMatrix R2 = R * vpRotationMatrix(vpThetaUVector(w[0] * 0.01, w[1] * 0.01, w[2] * 0.01));
      EXPECT_GT(R2[2][2], R[2][2] + 1e-6);
      EXPECT_NEAR(u[3], 0.0, 1e-12);
    }
    // A new measurement ends the outage.
    measuredSolve(task, pT, pB, v, attitude(0, 0, 0));
    EXPECT_NE(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_HOVER);
    EXPECT_EQ(task.getLastSolveSummary().outageDuration, 0.0);
  }
}
