// Behaviour of vpServoNMPC in closed loop against the independent 1 kHz truth plant (nmpcTestPlant.h), and its API
// contract: bad input, outage replay / propagation, hover timeout, predicted trajectory.
#include "../../../apps/nmpc-closed-loop/nmpcClosedLoop.h"
#include "nmpcSolverParam.h"

#include <visp3/common_app/vpRunStatistics.h>
#include <visp3/vs/vpServoException.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

namespace {
vpColVector vec3(double a, double b, double c)
{
  return vpColVector{a, b, c};
}
vpFeatureSphereSO3 featureOf(const nmpcTestPlant &p)
{
  vpFeatureSphereSO3 s;
  s.buildFrom(p.bearing(), p.range());
  return s;
}
} // namespace

class ServoNMPC : public nmpcSolverTest
{
};
NMPC_INSTANTIATE_SOLVERS(ServoNMPC);

TEST_P(ServoNMPC, StationaryApproachConvergesWithThePapersCharacter)
{
  vpServoNMPC task(nmpcTestConfig(GetParam()));
  nmpcLoopOptions opt; // target 20 m ahead, r* = 2, at rest, 15 s
  const nmpcLoopResult r = nmpcRunClosedLoop(task, opt);
  // Measured (both solvers): final range error 0.0025 m, max speed 6.2 m/s, max pitch 19.7 deg, in bound 1.000,
  // overshoot 0.035 m. The bounds: half the runner's 0.1 m settling tolerance, two thirds of the measured speed, 15 deg
  // over the measured pitch, 6 steps of 300 outside the bound, three times the measured overshoot.
  EXPECT_EQ(r.nanCommands, 0);
  EXPECT_LT(r.finalRangeError, 0.05);
  EXPECT_GT(r.maxSpeed, 4.0);     // aggressive ...
  EXPECT_LT(r.maxPitchDeg, 35.0); // ... but bounded by the visibility constraint
  EXPECT_GE(r.inBoundFraction, 0.98);
  EXPECT_LT(r.overshoot, 0.1);
}

TEST_P(ServoNMPC, MovingTargetIsTrackedAndKeptVisible)
{
  vpServoNMPCConfig cfg = nmpcTestConfig(GetParam());
  vpServoNMPC task(cfg);
  nmpcLoopOptions opt;
  opt.moving = true;
  opt.rStar = 3.0;
  opt.duration = 10.0;
  const nmpcLoopResult r = nmpcRunClosedLoop(task, opt);
  // Measured: in bound 1.000, max roll 45 deg, worst second-half |r - r*| 0.78 m (the S path's turns at 3 m).
  EXPECT_EQ(r.nanCommands, 0);
  EXPECT_GE(r.inBoundFraction, 0.98);
  EXPECT_GT(r.maxRollDeg, 20.0); // the S path needs banking
  double worst = 0;
  for (size_t i = r.rangeHistory.size() / 2; i < r.rangeHistory.size(); ++i)
    worst = std::max(worst, std::abs(r.rangeHistory[i] - 3.0));
  EXPECT_LT(worst, 1.0);
}

TEST_P(ServoNMPC, VisibilityConstraintKeepsTheTargetInTheBound)
{
  // Without the constraint the 20 m approach pitches the target out of the image bound; with it, it stays inside.
  vpServoNMPCConfig off = nmpcTestConfig(GetParam());
  off.visibility = vpServoNMPCConfig::VISIBILITY_OFF;
  vpServoNMPC taskOff(off);
  const nmpcLoopResult rOff = nmpcRunClosedLoop(taskOff, nmpcLoopOptions());
  vpServoNMPC taskOn(nmpcTestConfig(GetParam()));
  const nmpcLoopResult rOn = nmpcRunClosedLoop(taskOn, nmpcLoopOptions());
  // Measured: off, in bound 0.947 and max pitch 45 deg; on, 1.000 and 19.7 deg. 0.99 and 40 deg split them.
  EXPECT_LT(rOff.inBoundFraction, 0.99);
  EXPECT_GT(rOff.maxPitchDeg, 40.0);
  EXPECT_GE(rOn.inBoundFraction, 0.99);
  EXPECT_LT(rOn.maxPitchDeg, rOff.maxPitchDeg);
}

TEST_P(ServoNMPC, TimeToCollisionReducesOvershoot)
{
  // Shortened approach (12 m) with a light velocity weight: without a range constraint the vehicle overshoots r*.
  // The range constraints alone: the safety-distance row, beside any of them by default, is off.
  auto run = [](vpServoNMPCConfig::vpConstraintType c, double safetyWeight) {
    vpServoNMPCConfig cfg = nmpcTestConfig(GetParam());
    cfg.constraint = c;
    cfg.weightSafetyDistance = safetyWeight;
    cfg.weightVelocity = vpColVector(3, 0.1);
    vpServoNMPC task(cfg);
    nmpcLoopOptions opt;
    opt.startDistance = 12.0;
    opt.duration = 6.0;
    return nmpcRunClosedLoop(task, opt);
  };
  const nmpcLoopResult none = run(vpServoNMPCConfig::CONSTRAINT_NONE, 0.0);
  const nmpcLoopResult ttc = run(vpServoNMPCConfig::CONSTRAINT_TTC, 0.0);
  // Measured: overshoot 1.55 m without, 0.073 m with the TTC constraint (a factor of 21; asserted: 4).
  EXPECT_GT(none.overshoot, 0.5);
  EXPECT_LT(ttc.overshoot, 0.2);
  EXPECT_LT(ttc.overshoot, 0.25 * none.overshoot);
  // Without a range constraint but with the safety-distance row (the default weight), the truth plant's range
  // stays above distanceMin, which the approach without either crosses.
  const nmpcLoopResult floor = run(vpServoNMPCConfig::CONSTRAINT_NONE, vpServoNMPCConfig().weightSafetyDistance);
  const double rMin = vpServoNMPCConfig().distanceMin;
  std::printf("12 m approach, min range: no constraint %.3f m, safety-distance row only %.3f m, TTC %.3f m\n",
              none.minRange, floor.minRange, ttc.minRange);
  EXPECT_LT(none.minRange, rMin);
  EXPECT_GE(floor.minRange, rMin);
}

TEST_P(ServoNMPC, PredictionMatchesTheTruthPlantOverOneStep)
{
  vpServoNMPC task(nmpcTestConfig(GetParam()));
  nmpcTestPlant plant;
  plant.v = vec3(2.0, 0.3, 0.0);
  const vpColVector u = task.computeControlLaw(featureOf(plant), plant.v, plant.q());
  const vpMatrix X = task.getPredictedStates();
  const vpMatrix U = task.getPredictedInputs();
  const vpMatrix P = task.getPredictedRelativePositions();
  ASSERT_EQ(X.getRows(), 21u);
  ASSERT_EQ(X.getCols(), 12u);
  ASSERT_EQ(U.getRows(), 20u);
  ASSERT_EQ(P.getRows(), 21u);
  for (unsigned j = 0; j < 4; ++j)
    EXPECT_DOUBLE_EQ(U[0][j], u[j]);
  const vpNMPCPlan &plan = task.getPlan();
  EXPECT_NEAR(plan.range(0), plant.range(), 1e-9);
  EXPECT_NEAR(P[0][0], 20.0, 1e-9); // target 20 m ahead of the body origin, same height
  plant.step(u, 0.05);
  EXPECT_NEAR(plan.range(1), plant.range(), 1e-3);
  for (unsigned j = 0; j < 3; ++j)
    EXPECT_NEAR(plan.velocity(1)[j], plant.v[j], 1e-3);
  // Feature of stage 1 has the true bearing.
  const vpColVector n = plan.feature(1).getBearing(), nt = plant.bearing();
  EXPECT_NEAR((n - nt).frobeniusNorm(), 0, 1e-4);
  // Commands respect the documented limits.
  for (unsigned k = 0; k < U.getRows(); ++k) {
    EXPECT_GE(U[k][0], 2.0);
    EXPECT_LE(U[k][0], 20.0);
    EXPECT_LE(std::abs(U[k][1]), 6.0);
    EXPECT_LE(std::abs(U[k][2]), 6.0);
    EXPECT_LE(std::abs(U[k][3]), 2.0);
  }
}

TEST_P(ServoNMPC, BadInputThrowsAndLeavesTheTaskUsable)
{
  // Two tasks see the same valid measurements; one also gets invalid calls in between. Their outputs must agree.
  vpServoNMPC clean(nmpcTestConfig(GetParam())), abused(nmpcTestConfig(GetParam()));
  nmpcTestPlant plant;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 6; ++i) {
    const vpFeatureSphereSO3 s = featureOf(plant);
    EXPECT_THROW(abused.computeControlLaw(s, -1.0, plant.v, plant.q()), vpServoException);
    EXPECT_THROW(abused.computeControlLaw(s, nan, plant.v, plant.q()), vpServoException);
    EXPECT_THROW(abused.computeControlLaw(s, vec3(nan, 0, 0), plant.q()), vpServoException);
    EXPECT_THROW(abused.computeControlLaw(s, vpColVector(2, 0.0), plant.q()), vpServoException);
    EXPECT_THROW(abused.computeControlLaw(s, plant.v, vpQuaternionVector(0, 0, 0, 2)), vpServoException);
    EXPECT_THROW(abused.computeControlLawFromBearing(vec3(0, 0, 0), 5.0, plant.v, plant.q()), vpServoException);
    EXPECT_THROW(
        abused.computeControlLawFromBearing(vec3(0, 0, 1), std::numeric_limits<double>::infinity(), plant.v, plant.q()),
        vpServoException);
    EXPECT_THROW(abused.setHorizon(0, 0.05), vpServoException);
    EXPECT_THROW(abused.setHorizon(20, 0.0), vpServoException);
    EXPECT_THROW(abused.setHorizon(20, -0.05), vpServoException);
    EXPECT_THROW(abused.setLimits(10.0, 5.0, 6.0, 2.0), vpServoException);
    EXPECT_THROW(abused.setWeights(vec3(1, -1, 1), vec3(1, 1, 1), 1, 1, 1, vec3(1, 1, 1)), vpServoException);
    EXPECT_THROW(abused.setPenaltyWeights(-1.0, 1.0, 1.0), vpServoException);
    EXPECT_THROW(abused.setImageBound(500, 100, 72, 408), vpServoException);
    EXPECT_THROW(abused.setDesiredRelativePosition(vec3(nan, 0, 0)), vpServoException);
    EXPECT_THROW(abused.setDesiredRelativePositionHorizon(vpMatrix(5, 3)), vpServoException);
    EXPECT_THROW(abused.setTargetVelocity(vpColVector(3, nan)), vpServoException);
    EXPECT_THROW(abused.computeControlLaw(s, vec3(0, 0, -1e184), plant.q()), vpServoException); // rollout overflow
    EXPECT_THROW(abused.computeControlLaw(s, 1e-149, plant.v, plant.q()), vpServoException);
    EXPECT_THROW(abused.setVisibility(static_cast<vpServoNMPCConfig::vpVisibilityType>(42)), vpServoException);
    EXPECT_THROW(abused.setConstraint(static_cast<vpServoNMPCConfig::vpConstraintType>(42), 1.0), vpServoException);
    vpServoNMPCConfig bad = nmpcTestConfig(GetParam());
    bad.thrustMin = 30.0;
    EXPECT_THROW(vpServoNMPC{bad}, vpServoException);
    EXPECT_THROW(abused.setConfig(bad), vpServoException);
    for (double delay : {-0.01, 0.051, nan}) {
      vpServoNMPCConfig badDelay = nmpcTestConfig(GetParam());
      badDelay.actuationDelay = delay; // must lie in [0, dt]
      EXPECT_THROW(abused.setConfig(badDelay), vpServoException);
    }

    const vpColVector a = clean.computeControlLaw(s, plant.v, plant.q());
    const vpColVector b = abused.computeControlLaw(s, plant.v, plant.q());
    ASSERT_TRUE(vpAllFinite(b));
    for (unsigned j = 0; j < 4; ++j)
      EXPECT_DOUBLE_EQ(a[j], b[j]) << "step " << i;
    plant.step(a, 0.05);
  }
  EXPECT_EQ(abused.getConfig().horizon, 20u);
}

TEST_P(ServoNMPC, OutageReplaysTheStoredPlanThenHovers)
{
  vpServoNMPCConfig cfg = nmpcTestConfig(GetParam());
  cfg.outageMode = vpServoNMPCConfig::OUTAGE_REPLAY;
  cfg.outageTimeout = 0.2; // 4 steps
  vpServoNMPC task(cfg);
  nmpcTestPlant plant;
  const vpColVector u0 = task.computeControlLaw(featureOf(plant), plant.v, plant.q());
  const vpMatrix plan = task.getPredictedInputs();
  plant.step(u0, 0.05);
  for (unsigned k = 1; k <= 4; ++k) {
    const vpColVector u = task.computeControlLawWithoutMeasurement(plant.v, plant.q());
    EXPECT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_OUTAGE_REPLAY);
    for (unsigned j = 0; j < 4; ++j)
      EXPECT_DOUBLE_EQ(u[j], plan[k][j]) << "replayed stage " << k;
    plant.step(u, 0.05);
  }
  // Past the timeout: safe hover, no yaw rate.
  const vpColVector h = task.computeControlLawWithoutMeasurement(plant.v, plant.q());
  EXPECT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_HOVER);
  EXPECT_GT(task.getLastSolveSummary().outageDuration, 0.2);
  EXPECT_DOUBLE_EQ(h[3], 0.0);
  // Flying the hover command brings the vehicle to rest and level, within 4 s from the replay's motion and 6 s from a
  // fast flight (6 m/s forward, 2 m/s up, tilted): braking, not only levelling.
  auto hoverFor = [&](nmpcTestPlant &p, double seconds) {
    vpColVector uh = task.computeControlLawWithoutMeasurement(p.v, p.q());
    for (int i = 0; i < static_cast<int>(seconds / 0.05); ++i) {
      p.step(uh, 0.05);
      uh = task.computeControlLawWithoutMeasurement(p.v, p.q());
      EXPECT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_HOVER);
    }
  };
  // At rest to 0.1 m/s and level to 2 deg (measured: 0.014 m/s and 0.03 deg; 0.032 m/s from the fast flight).
  hoverFor(plant, 4.0);
  EXPECT_GT(plant.R[2][2], std::cos(vpMath::rad(2.0)));
  EXPECT_LT(plant.v.frobeniusNorm(), 0.1);
  nmpcTestPlant fast = plant;
  fast.v = vpColVector{6.0, 0.0, 2.0};
  fast.R = vpRotationMatrix(vpThetaUVector(0.2, 0.3, 0.0));
  hoverFor(fast, 6.0);
  EXPECT_GT(fast.R[2][2], std::cos(vpMath::rad(2.0)));
  EXPECT_LT(fast.v.frobeniusNorm(), 0.1);
  // A new measurement resumes solving.
  task.computeControlLaw(featureOf(plant), plant.v, plant.q());
  EXPECT_NE(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_HOVER);
}

// computeSafeHover(): the same braking hover on request, whatever the outage state; bad input throws.
TEST_P(ServoNMPC, SafeHoverOnRequestBrakesToRest)
{
  vpServoNMPC task(nmpcTestConfig(GetParam()));
  nmpcTestPlant plant;
  task.computeControlLaw(featureOf(plant), plant.v, plant.q());
  plant.v = vpColVector{5.0, -1.0, 1.0};
  plant.R = vpRotationMatrix(vpThetaUVector(-0.2, 0.25, 0.0));
  for (int i = 0; i < 120; ++i) { // 6 s
    const vpColVector u = task.computeSafeHover(plant.v, plant.q());
    ASSERT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_HOVER);
    EXPECT_DOUBLE_EQ(u[3], 0.0);
    plant.step(u, 0.05);
  }
  EXPECT_LT(plant.v.frobeniusNorm(), 0.1);
  EXPECT_GT(plant.R[2][2], std::cos(vpMath::rad(2.0)));
  EXPECT_THROW(task.computeSafeHover(vpColVector(3, std::numeric_limits<double>::quiet_NaN()), plant.q()),
               vpServoException);
  EXPECT_THROW(task.computeSafeHover(plant.v, vpQuaternionVector(0, 0, 0, 2)), vpServoException);
  // A measurement afterwards solves again.
  task.computeControlLaw(featureOf(plant), plant.v, plant.q());
  EXPECT_NE(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_HOVER);
}

TEST_P(ServoNMPC, OutagePropagationTracksTheTrueFeature)
{
  // Drop 0.5 s of measurements in the middle of the approach: the propagated feature must stay close to the truth,
  // and the flight must still converge.
  vpServoNMPC task(nmpcTestConfig(GetParam())); // OUTAGE_PROPAGATE, 1 s timeout
  nmpcTestPlant plant;
  double worstRange = 0, worstBearing = 0;
  for (int i = 0; i < 300; ++i) {
    const bool dropped = i >= 30 && i < 40;
    const vpColVector u = dropped ? task.computeControlLawWithoutMeasurement(plant.v, plant.q())
                                  : task.computeControlLaw(featureOf(plant), plant.v, plant.q());
    ASSERT_TRUE(vpAllFinite(u));
    if (dropped) {
      EXPECT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_OUTAGE_PROPAGATED);
      const vpNMPCPlan &plan = task.getPlan();
      worstRange = std::max(worstRange, std::abs(plan.range(0) - plant.range()));
      worstBearing = std::max(worstBearing, (plan.feature(0).getBearing() - plant.bearing()).frobeniusNorm());
    }
    plant.step(u, 0.05);
  }
  EXPECT_LT(worstRange, 0.05);           // measured 3e-4 m
  EXPECT_LT(worstBearing, 0.01);         // measured 5e-6
  EXPECT_NEAR(plant.range(), 1.9, 0.05); // default p* = (2, 0, 0) from the body origin, camera 0.1 m ahead
}

TEST_P(ServoNMPC, TimeVaryingReferenceAndTargetVelocityAreUsed)
{
  vpServoNMPC task(nmpcTestConfig(GetParam()));
  nmpcTestPlant plant;
  plant.pT = vec3(5.0, 0.0, 1.0);
  // Reference moving from 5 m to 3 m over the horizon: the plan must end closer than with the constant 5 m.
  vpMatrix ref(20, 3, 0.0);
  for (unsigned k = 0; k < 20; ++k)
    ref[k][0] = 5.0 - 2.0 * (k + 1) / 20.0;
  task.setDesiredRelativePositionHorizon(ref);
  task.computeControlLaw(featureOf(plant), plant.v, plant.q());
  const double endRamp = task.getPredictedRelativePositions()[20][0];
  vpServoNMPC still(nmpcTestConfig(GetParam()));
  still.setDesiredRelativePosition(vec3(5.0, 0.0, 0.0));
  still.computeControlLaw(featureOf(plant), plant.v, plant.q());
  const double endStill = still.getPredictedRelativePositions()[20][0];
  EXPECT_LT(endRamp, endStill - 0.5); // measured 4.38 vs 5.00 m
  // A target receding at 2 m/s is predicted to recede: the zero-input prediction grows the range.
  vpServoNMPC follow(nmpcTestConfig(GetParam()));
  follow.setDesiredRelativePosition(vec3(5.0, 0.0, 0.0));
  follow.setTargetVelocity(vec3(2.0, 0.0, 0.0));
  follow.computeControlLaw(featureOf(plant), plant.v, plant.q());
  EXPECT_GT(follow.getPlan().range(20), 5.0); // measured 5.95 m
}

TEST_P(ServoNMPC, TiltGuardRightsAnInvertedVehicleAndResumes)
{
  // Upside down (roll 180 deg) and 5 deg off, the target 6 m ahead along world x: before the tilt guard the solver kept
  // such a vehicle inverted (the tilt residual's gradient vanishes at 180 deg) and thrust pushed it down.
  vpServoNMPC task(nmpcTestConfig(GetParam()));
  nmpcTestPlant plant;
  plant.pT = vec3(6.0, 0.0, 1.0);
  plant.R = vpRotationMatrix(vpThetaUVector(vpMath::rad(180.0), vpMath::rad(5.0), 0.0));
  const vpColVector u = task.computeControlLaw(featureOf(plant), plant.v, plant.q());
  EXPECT_EQ(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_TILT_GUARD);
  EXPECT_DOUBLE_EQ(u[0], task.getConfig().thrustMin); // no thrust towards the ground
  EXPECT_GT(std::hypot(u[1], u[2]), 1.0);             // levelling rate, even when exactly inverted
  EXPECT_DOUBLE_EQ(u[3], 0.0);
  // Flown on the truth plant for 3 s (measurement whenever the target is in front of the camera): upright (< 20 deg)
  // within 2.5 s (measured: 1.05 s), and once upright never again beyond the safety tilt (measured 45 deg, safety
  // 75 deg), the solver having taken over.
  vpColVector uk = u;
  double firstUprightT = -1, worstAfterDeg = 0;
  for (int i = 1; i <= 60; ++i) {
    plant.step(uk, 0.05);
    const double tiltDeg = vpMath::deg(std::acos(std::max(-1.0, std::min(1.0, plant.R[2][2]))));
    if (firstUprightT < 0 && tiltDeg < 20.0)
      firstUprightT = 0.05 * i;
    if (firstUprightT >= 0)
      worstAfterDeg = std::max(worstAfterDeg, tiltDeg);
    uk = plant.cameraPoint()[2] > 0 ? task.computeControlLaw(featureOf(plant), plant.v, plant.q())
                                    : task.computeControlLawWithoutMeasurement(plant.v, plant.q());
    ASSERT_TRUE(vpAllFinite(uk));
  }
  std::cout << "inverted start: upright after " << firstUprightT << " s, then max tilt " << worstAfterDeg << " deg, z "
            << plant.p[2] << " m" << std::endl;
  EXPECT_GE(firstUprightT, 0.0);
  EXPECT_LE(firstUprightT, 2.5);
  EXPECT_LT(worstAfterDeg, vpMath::deg(task.getConfig().tiltSafety));
  EXPECT_GT(plant.p[2], -10.0); // fell less than 11 m while righting itself
  task.computeControlLaw(featureOf(plant), plant.v, plant.q());
  EXPECT_NE(task.getLastSolveStatus(), vpServoNMPCSummary::STATUS_TILT_GUARD);
}
