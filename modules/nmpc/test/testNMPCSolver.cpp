// vpNMPCSolver and vpNMPCPlan: the plan's named accessors against the geometry they must satisfy (relative position,
// attitude, bearing, range, SO(3) feature), the warm start by shifting, the solver against the task it sits under,
// and the task's explicit outage call against the simulator's truth.
#include "../../../apps/nmpc-closed-loop/nmpcClosedLoop.h"
#include "nmpcQuadrotorCamera.h"

#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/quadrotor/vpQuadrotorSimulator.h>
#include <visp3/sphere/vpSphereSO3.h>

#include <gtest/gtest.h>

#include <cmath>

namespace {
double angleDeg(const vpColVector &a, const vpColVector &b)
{
  // atan2 of the cross and dot products: accurate near 0 (acos is not).
  return vpMath::deg(std::atan2(vpColVector::crossProd(a, b).frobeniusNorm(), vpColVector::dotProd(a, b)));
}

// A solver flown a few steps in \p sim from rest at (0, 0, 1) (so that the plan pitches, rolls and moves), then solved
// once more; \p sim is left in the flown state.
vpNMPCSolver flownSolver(vpQuadrotorSimulator &sim, const vpColVector &pT)
{
  sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  vpNMPCSolver solver(nmpcTestConfig());
  solver.setDesiredRelativePosition(vpColVector{4.0, 0.0, 0.0});
  for (int i = 0; i < 15; ++i) {
    const vpQuadrotorState x = sim.getState();
    solver.setState(nmpcTrueFeature(x, pT), nmpcTrueFeature(x, pT).getRange(), x.v_W, x.q_WB);
    solver.solve();
    const vpColVector u = solver.getPlan().input(0);
    solver.setCommandInForce(u);
    sim.step(u, 0.05);
  }
  const vpQuadrotorState x = sim.getState();
  solver.setState(nmpcTrueFeature(x, pT), nmpcTrueFeature(x, pT).getRange(), x.v_W, x.q_WB);
  solver.solve();
  return solver;
}
} // namespace

TEST(NMPCSolver, PlanAccessorsAgreeWithTheGeometryOfEachStage)
{
  vpQuadrotorSimulator sim;
  const vpColVector pT{12.0, 2.0, 2.0};
  const vpNMPCSolver solver = flownSolver(sim, pT);
  const vpNMPCPlan &plan = solver.getPlan();
  const vpServoNMPCConfig &cfg = solver.getConfig();
  ASSERT_EQ(plan.getHorizon(), cfg.horizon);
  double maxTilt = 0;
  for (unsigned int k = 0; k <= plan.getHorizon(); ++k) {
    // Relative position, attitude, bearing and range of one stage: p = R_WB (R_BC n r + p_BC).
    const vpRotationMatrix R(plan.attitude(k));
    const vpColVector c = nmpcR_BC.t() * (R.t() * plan.relativePosition(k) - nmpcP_BC);
    EXPECT_NEAR(plan.range(k), c.frobeniusNorm(), 1e-9) << "stage " << k;
    EXPECT_LT(angleDeg(plan.bearing(k), c), 1e-6) << "stage " << k;
    // The SO(3) feature: its bearing C(q) e_z and its range are those of the stage.
    const vpFeatureSphereSO3 f = plan.feature(k);
    EXPECT_LT(angleDeg(f.getBearing(), c), 1e-6) << "stage " << k;
    EXPECT_NEAR(f.getRange(), c.frobeniusNorm(), 1e-9) << "stage " << k;
    // Rotation matrix and quaternion accessors describe the same attitude; the tilt is that of the body z axis.
    const vpRotationMatrix Rm = plan.rotation(k);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        EXPECT_NEAR(Rm[i][j], R[i][j], 1e-12);
    EXPECT_NEAR(plan.tilt(k), std::acos(std::max(-1.0, std::min(1.0, Rm[2][2]))), 1e-7);
    maxTilt = std::max(maxTilt, plan.tilt(k));
    // The matrix form holds the same numbers.
    const vpMatrix X = plan.getStates();
    EXPECT_EQ(X[k][11], plan.range(k));
    EXPECT_EQ(X[k][0], plan.velocity(k)[0]);
  }
  EXPECT_GT(maxTilt, vpMath::rad(2.0)); // the plan manoeuvres: the checks above see non-trivial attitudes
  // Consecutive stages: the relative position moves by -int v_W dt (static target), the trapezoid of the velocities
  // to the accuracy of the thrust's rotation within a step.
  for (unsigned int k = 0; k < plan.getHorizon(); ++k) {
    const vpColVector dp = plan.relativePosition(k + 1) - plan.relativePosition(k);
    const vpColVector trap = -0.5 * cfg.dt * (plan.velocity(k) + plan.velocity(k + 1));
    EXPECT_LT((dp - trap).frobeniusNorm(), 2e-3) << "step " << k;
  }
  // Stage 0 is the measured state (no actuation lag configured).
  const vpColVector c0 = nmpcCameraPoint(sim.getState(), pT);
  EXPECT_NEAR(plan.range(0), c0.frobeniusNorm(), 1e-9);
  for (unsigned int i = 0; i < 3; ++i)
    EXPECT_NEAR(plan.velocity(0)[i], sim.getState().v_W[i], 1e-12);
}

TEST(NMPCSolver, PlannedInputsRespectTheBoundsAndMatchTheMatrixForms)
{
  vpQuadrotorSimulator sim;
  const vpNMPCSolver solver = flownSolver(sim, vpColVector{12.0, -2.0, 0.5});
  const vpNMPCPlan &plan = solver.getPlan();
  const vpServoNMPCConfig &cfg = solver.getConfig();
  const vpMatrix U = plan.getInputs(), C = solver.getControls();
  ASSERT_EQ(U.getRows(), cfg.horizon);
  for (unsigned int k = 0; k < plan.getHorizon(); ++k) {
    const vpColVector u = plan.input(k);
    EXPECT_GE(u[0], cfg.thrustMin);
    EXPECT_LE(u[0], cfg.thrustMax);
    EXPECT_LE(std::abs(u[1]), cfg.rateXYMax);
    EXPECT_LE(std::abs(u[2]), cfg.rateXYMax);
    EXPECT_LE(std::abs(u[3]), cfg.rateZMax);
    for (unsigned int j = 0; j < 4; ++j) {
      EXPECT_EQ(U[k][j], u[j]);
      EXPECT_EQ(C[k][j], u[j]);
    }
  }
  EXPECT_THROW(plan.input(plan.getHorizon()), vpException);
  EXPECT_THROW(plan.velocity(plan.getHorizon() + 1), vpException);
}

TEST(NMPCSolver, PlanPredictsTheSimulatorFedTheSamePlan)
{
  vpQuadrotorSimulator sim;
  const vpColVector pT{12.0, 1.0, 1.5};
  const vpNMPCSolver solver = flownSolver(sim, pT);
  const vpNMPCPlan &plan = solver.getPlan();
  double worstBearingDeg = 0, worstRange = 0;
  for (unsigned int k = 0; k < 10; ++k) {
    sim.step(plan.input(k), 0.05);
    const vpColVector c = nmpcCameraPoint(sim.getState(), pT);
    worstRange = std::max(worstRange, std::abs(plan.range(k + 1) - c.frobeniusNorm()));
    worstBearingDeg = std::max(worstBearingDeg, angleDeg(plan.feature(k + 1).getBearing(), c));
  }
  // Same bounds as the task's prediction-drift test (the simulator's rate loop and lags are not in the model).
  EXPECT_LT(worstRange, 0.15);
  EXPECT_LT(worstBearingDeg, 6.0);
}

TEST(NMPCSolver, WarmStartIsThePreviousPlanShiftedByOneStep)
{
  vpQuadrotorSimulator sim;
  vpNMPCSolver solver = flownSolver(sim, vpColVector{12.0, 1.0, 1.5});
  const vpMatrix before = solver.getPlan().getInputs();
  solver.advancePlan();
  const vpNMPCPlan &plan = solver.getPlan();
  const unsigned int N = plan.getHorizon();
  for (unsigned int k = 0; k + 1 < N; ++k)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_EQ(plan.input(k)[j], before[k + 1][j]) << "stage " << k;
  for (unsigned int j = 0; j < 4; ++j)
    EXPECT_EQ(plan.input(N - 1)[j], before[N - 1][j]); // the last input is repeated
}

TEST(NMPCSolver, TheTaskCommandsTheSolversFirstInput)
{
  // The task is the solver plus a policy: on a nominal measurement it flies the solver's first planned input (the
  // policy's disturbance estimate off, which the bare solver does not have).
  vpServoNMPCConfig cfg = nmpcTestConfig();
  cfg.disturbanceTimeConstant = 0;
  vpServoNMPC task(cfg);
  vpNMPCSolver solver(cfg);
  vpQuadrotorSimulator sim;
  sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  const vpColVector pT{10.0, 1.0, 1.5};
  for (int i = 0; i < 10; ++i) {
    const vpQuadrotorState x = sim.getState();
    const vpFeatureSphereSO3 s = nmpcTrueFeature(x, pT);
    const vpColVector u = task.computeControlLaw(s, x.v_W, x.q_WB);
    solver.setState(s, s.getRange(), x.v_W, x.q_WB);
    solver.solve();
    const vpColVector us = solver.getPlan().input(0);
    solver.setCommandInForce(us);
    ASSERT_EQ(task.getLastSolveStatus() == vpServoNMPCSummary::STATUS_TILT_GUARD, false);
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_EQ(u[j], us[j]) << "step " << i;
    EXPECT_EQ(task.getPlan().getStates(), solver.getPlan().getStates());
    sim.step(u, 0.05);
  }
}

TEST(NMPCSolver, BadInputThrowsAndLeavesTheSolverUnchanged)
{
  vpNMPCSolver solver(nmpcTestConfig());
  EXPECT_THROW(solver.solve(), vpException); // no state yet
  EXPECT_THROW(solver.advancePlan(), vpException);
  EXPECT_TRUE(solver.getPlan().empty());
  EXPECT_THROW(solver.getPlan().velocity(0), vpException);
  const vpQuaternionVector q(0, 0, 0, 1);
  solver.setState(vpColVector{0, 0, 1}, 5.0, vpColVector{0, 0, 0}, q);
  const vpColVector p = solver.getRelativePosition();
  EXPECT_NEAR(p[0], 5.1, 1e-12); // camera 0.1 m ahead of the body origin, looking forward
  EXPECT_THROW(solver.setState(vpColVector{0, 0, 0}, 5.0, vpColVector{0, 0, 0}, q), vpException);
  EXPECT_THROW(solver.setState(vpColVector{0, 0, 1}, -1.0, vpColVector{0, 0, 0}, q), vpException);
  EXPECT_THROW(solver.setState(vpColVector{0, 0, 1}, 5.0, vpColVector{NAN, 0, 0}, q), vpException);
  EXPECT_THROW(solver.setState(vpColVector{0, 0, 1}, 5.0, vpColVector{0, 0, 0}, vpQuaternionVector(0, 0, 0, 2)),
               vpException);
  EXPECT_THROW(solver.setCommandInForce(vpColVector{NAN, 0, 0, 0}), vpException);
  EXPECT_FALSE(solver.setStateFromRelativePosition(vpColVector{0.0, 0.0, 0.0} + nmpcP_BC, vpColVector{0, 0, 0}, q));
  EXPECT_EQ(solver.getRelativePosition(), p);
  EXPECT_THROW(solver.setTargetPrediction(vpMatrix(3, 6)), vpException);
  vpServoNMPCConfig bad = nmpcTestConfig();
  bad.dt = -1;
  EXPECT_THROW(solver.setConfig(bad), vpException);
  EXPECT_EQ(solver.getConfig().dt, nmpcTestConfig().dt);
  const vpServoNMPCSummary &sum = solver.solve();
  EXPECT_NE(sum.status, vpServoNMPCSummary::STATUS_NONE);
  EXPECT_FALSE(solver.getPlan().empty());
}

TEST(NMPCSolver, ExplicitOutageCallPropagatesTheTrueGeometryInTheSimulator)
{
  // Measurements for 1 s, then none: the task's explicit outage call propagates the relative position with the
  // measured velocity and keeps solving (status OUTAGE_PROPAGATED) until the timeout, then hovers. Against the
  // simulator's truth, the propagated state (stage 0 of the plan, no actuation lag configured) stays on the target.
  vpServoNMPCConfig cfg = nmpcTestConfig();
  cfg.outageTimeout = 0.5;
  vpServoNMPC task(cfg);
  task.setDesiredRelativePosition(vpColVector{4.0, 0.0, 0.0});
  vpQuadrotorSimulator sim;
  sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  const vpColVector pT{12.0, 1.0, 1.5};
  for (int i = 0; i < 20; ++i) {
    const vpQuadrotorState x = sim.getState();
    sim.step(task.computeControlLaw(nmpcTrueFeature(x, pT), x.v_W, x.q_WB), 0.05);
  }
  double worstPos = 0;
  int propagated = 0, hover = 0;
  for (int i = 0; i < 15; ++i) {
    const vpQuadrotorState x = sim.getState();
    const vpColVector u = task.computeControlLawWithoutMeasurement(x.v_W, x.q_WB);
    const vpServoNMPCSummary::vpStatus st = task.getLastSolveStatus();
    if (st == vpServoNMPCSummary::STATUS_OUTAGE_PROPAGATED) {
      ++propagated;
      EXPECT_NEAR(task.getLastSolveSummary().outageDuration, 0.05 * (i + 1), 1e-9);
      const vpColVector pTrue = pT - x.p_W;
      worstPos = std::max(worstPos, (task.getPlan().relativePosition(0) - pTrue).frobeniusNorm());
      EXPECT_EQ(u, task.getPlan().input(0));
    } else {
      EXPECT_EQ(st, vpServoNMPCSummary::STATUS_HOVER) << "step " << i;
      EXPECT_GT(0.05 * (i + 1), cfg.outageTimeout);
      ++hover;
    }
    sim.step(u, 0.05);
  }
  EXPECT_EQ(propagated, 10); // 0.05 .. 0.5 s
  EXPECT_EQ(hover, 5);
  // The trapezoid of the measured velocity against the simulator's exact integration over 0.5 s of manoeuvre.
  EXPECT_LT(worstPos, 0.02);
}
