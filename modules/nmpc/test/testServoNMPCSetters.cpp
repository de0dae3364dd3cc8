/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
// The setters of vpServoNMPC and vpNMPCSolver on their success path, each checked by its effect on the plan against
// an independent truth: the kinematics of the plan, the geometry of the measurement, the limits and weights given.
#include <visp3/core/vpMath.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/nmpc/vpServoNMPC.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {
const vpQuaternionVector kLevel(0, 0, 0, 1);

//! The default configuration with a generous wall-time cap: the plans must not depend on the machine load.
vpServoNMPCConfig nmpcTestConfig()
{
  vpServoNMPCConfig c;
  c.maxSolveTime = 1.0;
  return c;
}

//! Unit bearing along (x, y, 1) in the camera frame.
vpColVector ahead(double x, double y)
{
  vpColVector n({x, y, 1.0});
  n.normalize();
  return n;
}

bool hasTerm(const vpServoNMPCSummary &s, const std::string &name)
{
  const std::vector<std::string> names = s.termNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}
} // namespace

// setHorizon(N, dt): N stages of dt. The static target's relative position follows the planned velocity over each
// stage, p_{k+1} - p_k = -(v_k + v_{k+1}) dt / 2 up to dt^3 |jerk| / 12 (below 2e-3 m here); with the default 0.05 s
// the same plan would be off by 0.05 s x 3 m/s = 0.15 m.
TEST(ServoNMPCSetters, HorizonSetsTheNumberAndDurationOfTheStages)
{
  vpServoNMPC task(nmpcTestConfig());
  task.setHorizon(12, 0.1);
  task.computeControlLawFromBearing(ahead(0.1, 0.05), 8.0, vpColVector({3.0, 0.0, 0.0}), kLevel);
  const vpNMPCPlan &plan = task.getPlan();
  ASSERT_EQ(plan.getHorizon(), 12u);
  EXPECT_EQ(task.getPredictedInputs().getRows(), 12u);
  EXPECT_EQ(task.getPredictedRelativePositions().getRows(), 13u);
  for (unsigned int k = 0; k < 12; ++k) {
    const vpColVector dp = plan.relativePosition(k + 1) - plan.relativePosition(k);
    const vpColVector mid = 0.5 * (plan.velocity(k) + plan.velocity(k + 1));
    for (unsigned int i = 0; i < 3; ++i)
      EXPECT_NEAR(dp[i], -mid[i] * 0.1, 2e-3) << "stage " << k << " axis " << i;
  }
}

// setLimits(): every planned input inside the new limits, and a far target makes the plan use them (some input at a
// bound: the limits are active, not only satisfied).
TEST(ServoNMPCSetters, LimitsBoundEveryPlannedInput)
{
  vpServoNMPC task(nmpcTestConfig());
  const double cMin = 6.0, cMax = 12.0, wXY = 0.8, wZ = 0.3;
  task.setLimits(cMin, cMax, wXY, wZ);
  task.computeControlLawFromBearing(ahead(0.3, 0.1), 15.0, vpColVector(3, 0.0), kLevel);
  const vpNMPCPlan &plan = task.getPlan();
  int atBound = 0;
  for (unsigned int k = 0; k < plan.getHorizon(); ++k) {
    const vpColVector u = plan.input(k);
    EXPECT_GE(u[0], cMin - 1e-9);
    EXPECT_LE(u[0], cMax + 1e-9);
    EXPECT_LE(std::fabs(u[1]), wXY + 1e-9);
    EXPECT_LE(std::fabs(u[2]), wXY + 1e-9);
    EXPECT_LE(std::fabs(u[3]), wZ + 1e-9);
    atBound += (u[0] > cMax - 1e-6 || u[0] < cMin + 1e-6 || std::fabs(u[1]) > wXY - 1e-6 ||
                std::fabs(u[2]) > wXY - 1e-6 || std::fabs(u[3]) > wZ - 1e-6);
  }
  EXPECT_GT(atBound, 0) << "the limits must be active for this test";
}

// setCameraExtrinsics(): stage 0 of the plan is the measurement put in the body frame by the new extrinsics,
// p_0 = R_WB (p_BC + R_BC r n_C) (level vehicle at rest, no actuation delay: the plan starts at the measurement).
TEST(ServoNMPCSetters, CameraExtrinsicsPlaceTheMeasurement)
{
  vpServoNMPC task(nmpcTestConfig());
  const vpColVector p_BC({0.2, 0.05, -0.1});
  const vpRotationMatrix R_BC =
      vpRotationMatrix({0, 0, 1, -1, 0, 0, 0, -1, 0}) * vpRotationMatrix(vpRxyzVector(0.1, -0.2, 0.05));
  task.setCameraExtrinsics(p_BC, R_BC);
  const vpColVector n = ahead(0.1, -0.05);
  const double r = 5.0;
  task.computeControlLawFromBearing(n, r, vpColVector(3, 0.0), kLevel);
  const vpColVector expected = p_BC + vpColVector(R_BC * (r * n));
  const vpColVector p0 = task.getPlan().relativePosition(0);
  for (unsigned int i = 0; i < 3; ++i)
    EXPECT_NEAR(p0[i], expected[i], 1e-9) << "axis " << i;
}

// setConstraint() and setVisibility() choose the terms of the problem (the names of doc/nmpc.md), and the distance
// constraint keeps the planned range above its minimum: from 5 m towards r* = 2 m with r_min = 4 m, every planned
// camera range stays above 4 m less the hinge's softness (0.3 m, the planned ranges reach 3.8-4 m).
TEST(ServoNMPCSetters, ConstraintAndVisibilityChooseTheTerms)
{
  // A safety distance of 4 m beyond p* = 2 m: refused while the safety-distance row would hold the vehicle there
  // too (the two would fight the position objective), the task unchanged; accepted with the row off.
  vpServoNMPC guarded(nmpcTestConfig());
  EXPECT_THROW(guarded.setConstraint(vpServoNMPCConfig::CONSTRAINT_DISTANCE, 4.0), vpException);
  EXPECT_EQ(guarded.getConfig().constraint, vpServoNMPCConfig::CONSTRAINT_TTC);
  EXPECT_EQ(guarded.getConfig().distanceMin, vpServoNMPCConfig().distanceMin);
  vpServoNMPCConfig cfg = nmpcTestConfig();
  cfg.weightSafetyDistance = 0.0;
  vpServoNMPC task(cfg);
  task.setConstraint(vpServoNMPCConfig::CONSTRAINT_DISTANCE, 4.0);
  task.setVisibility(vpServoNMPCConfig::VISIBILITY_VIRTUAL);
  task.computeControlLawFromBearing(ahead(0.0, 0.0), 5.0, vpColVector({2.0, 0.0, 0.0}), kLevel);
  const vpServoNMPCSummary &sum = task.getLastSolveSummary();
  EXPECT_TRUE(hasTerm(sum, "distance"));
  EXPECT_FALSE(hasTerm(sum, "ttc"));
  EXPECT_TRUE(hasTerm(sum, "virtual_visibility"));
  EXPECT_FALSE(hasTerm(sum, "visibility"));
  const vpNMPCPlan &plan = task.getPlan();
  for (unsigned int k = 0; k <= plan.getHorizon(); ++k)
    EXPECT_GT(plan.range(k), 4.0 - 0.3) << "stage " << k;
  task.setConstraint(vpServoNMPCConfig::CONSTRAINT_NONE, 0.0);
  task.setVisibility(vpServoNMPCConfig::VISIBILITY_OFF);
  task.computeControlLawFromBearing(ahead(0.0, 0.0), 5.0, vpColVector({2.0, 0.0, 0.0}), kLevel);
  EXPECT_FALSE(hasTerm(task.getLastSolveSummary(), "distance"));
  EXPECT_FALSE(hasTerm(task.getLastSolveSummary(), "virtual_visibility"));
}

// setWeights() and setPenaltyWeights(): a zero weight makes its term cost exactly zero (w e^2 = 0 for any e), while
// the same problem with the default weights has a positive cost on each of these terms.
TEST(ServoNMPCSetters, ZeroWeightsZeroTheirTerms)
{
  auto solve = [](vpServoNMPC &task) {
    // Target off-centre, closing fast, vehicle pitched: every term below is loaded with the default weights.
    task.computeControlLawFromBearing(ahead(0.35, 0.25), 6.0, vpColVector({4.0, 0.5, 0.0}),
                                      vpQuaternionVector(0, 0.2, 0, std::sqrt(1 - 0.04)));
    return task.getLastSolveSummary();
  };
  vpServoNMPC loaded(nmpcTestConfig());
  const vpServoNMPCSummary ref = solve(loaded);
  for (const char *name : {"perception", "tilt", "visibility", "ttc"})
    EXPECT_GT(ref.termCost(name), 0.0) << name;
  vpServoNMPC task(nmpcTestConfig());
  task.setWeights(vpColVector({1, 1, 1}), vpColVector({1, 1, 1}), 0.0, 0.0, 1.0, vpColVector({1, 1, 1}));
  task.setPenaltyWeights(0.0, 0.0, 1.0);
  const vpServoNMPCSummary sum = solve(task);
  for (const char *name : {"perception", "tilt", "visibility", "ttc"})
    EXPECT_EQ(sum.termCost(name), 0.0) << name;
}

// setImageBound() and setCameraParameters() place the visibility bound in pixels. A target at x = 0.35 (u = 533 px,
// inside the default bound that ends at 654.5 px) costs a little visibility penalty as the approach pitches it; a
// bound ending 20 px right of the principal point puts it outside (asserted: 100 times the penalty). The
// intrinsics convert the bound: doubling px and py with the same pixel bound is the original camera with the bound
// halved about the principal point, the same normalised bound, so the same plan to rounding.
TEST(ServoNMPCSetters, ImageBoundAndIntrinsicsPlaceTheVisibilityBound)
{
  auto solve = [](vpServoNMPC &task) {
    task.computeControlLawFromBearing(ahead(0.35, 0.1), 6.0, vpColVector(3, 0.0), kLevel);
    return task.getLastSolveSummary();
  };
  vpServoNMPC def(nmpcTestConfig());
  const vpServoNMPCConfig &c = def.getConfig();
  const vpCameraParameters cam = c.cam;
  ASSERT_LT(cam.get_u0() + 0.35 * cam.get_px(), c.boundUMax - 20.0) << "the premise: inside the default bound";
  const vpServoNMPCSummary d = solve(def);
  const double wide = d.termCost("visibility");
  vpServoNMPC narrow(nmpcTestConfig());
  narrow.setImageBound(c.boundUMin, cam.get_u0() + 20.0, c.boundVMin, c.boundVMax);
  EXPECT_GT(solve(narrow).termCost("visibility"), 100.0 * wide);

  vpServoNMPC zoomed(nmpcTestConfig());
  zoomed.setCameraParameters(vpCameraParameters(2 * cam.get_px(), 2 * cam.get_py(), cam.get_u0(), cam.get_v0()));
  vpServoNMPC halved(nmpcTestConfig());
  auto half = [](double b, double centre) { return centre + 0.5 * (b - centre); };
  halved.setImageBound(half(c.boundUMin, cam.get_u0()), half(c.boundUMax, cam.get_u0()),
                       half(c.boundVMin, cam.get_v0()), half(c.boundVMax, cam.get_v0()));
  const vpServoNMPCSummary z = solve(zoomed), h = solve(halved);
  EXPECT_GT(std::fabs(z.finalCost - d.finalCost), 1e-3 * d.finalCost) << "the premise: the intrinsics change the plan";
  EXPECT_NEAR(z.termCost("visibility"), h.termCost("visibility"), 1e-6 * h.termCost("visibility"));
  EXPECT_NEAR(z.finalCost, h.finalCost, 1e-6 * h.finalCost);
  const vpColVector uz = zoomed.getPlan().input(0), uh = halved.getPlan().input(0);
  for (unsigned int i = 0; i < 4; ++i)
    EXPECT_NEAR(uz[i], uh[i], 1e-6) << "input " << i;
}

// vpNMPCSolver::setDisturbanceAcceleration(): the model adds the constant acceleration a to the dynamics, so the same
// (hover) controls from the same state predict velocities a t and positions a t^2 / 2 apart (relative position:
// target minus body, so -a t^2 / 2), the exact kinematics of a constant acceleration.
TEST(ServoNMPCSetters, DisturbanceAccelerationShiftsThePredictionByItsKinematics)
{
  vpServoNMPCConfig cfg = nmpcTestConfig();
  vpNMPCSolver solver(cfg);
  EXPECT_FALSE(solver.hasPlan());
  const vpColVector v_W({1.0, -0.5, 0.2});
  solver.setState(ahead(0.1, 0.0), 6.0, v_W, kLevel);
  const vpColVector v = solver.getVelocity();
  for (unsigned int i = 0; i < 3; ++i)
    EXPECT_EQ(v[i], v_W[i]);
  solver.resetPlanToHover();
  const vpNMPCPlan free = solver.getPlan();
  const vpColVector a({0.4, -0.3, 0.8});
  solver.setDisturbanceAcceleration(a);
  solver.resetPlanToHover();
  const vpNMPCPlan &pushed = solver.getPlan();
  ASSERT_EQ(pushed.getHorizon(), cfg.horizon);
  for (unsigned int k = 0; k <= cfg.horizon; ++k) {
    const double t = k * cfg.dt;
    const vpColVector dv = pushed.velocity(k) - free.velocity(k);
    const vpColVector dp = pushed.relativePosition(k) - free.relativePosition(k);
    for (unsigned int i = 0; i < 3; ++i) {
      EXPECT_NEAR(dv[i], a[i] * t, 1e-9) << "stage " << k;
      EXPECT_NEAR(dp[i], -0.5 * a[i] * t * t, 1e-9) << "stage " << k;
    }
  }
  solver.solve();
  EXPECT_TRUE(solver.hasPlan());
}

// computeControlLawFromPrediction(): solved as a measurement (the same command as computeControlLawFromBearing() of a
// twin task fed the same numbers), but counted as an outage: STATUS_OUTAGE_PROPAGATED with the outage growing by dt
// per call, then the safe hover once it outlasts outageTimeout (STATUS_HOVER, the command of computeSafeHover()).
TEST(ServoNMPCSetters, PredictionStepIsSolvedAsAMeasurementAndCountedAsAnOutage)
{
  vpServoNMPCConfig cfg = nmpcTestConfig();
  cfg.outageTimeout = 0.2;         // 4 steps of 0.05 s
  cfg.disturbanceTimeConstant = 0; // no disturbance estimate: the twins differ only by the kind of the call
  vpServoNMPC predicted(cfg), measured(cfg), hover(cfg);
  const vpColVector v_W({2.0, 0.1, 0.0});
  predicted.computeControlLawFromBearing(ahead(0.1, 0.05), 7.0, v_W, kLevel);
  measured.computeControlLawFromBearing(ahead(0.1, 0.05), 7.0, v_W, kLevel);
  hover.computeControlLawFromBearing(ahead(0.1, 0.05), 7.0, v_W, kLevel);
  for (unsigned int k = 1; k <= 6; ++k) {
    const vpColVector n = ahead(0.1 + 0.01 * k, 0.05);
    const double r = 7.0 - 0.1 * k;
    const vpColVector up = predicted.computeControlLawFromPrediction(n, r, v_W, kLevel);
    const vpServoNMPCSummary &sum = predicted.getLastSolveSummary();
    EXPECT_NEAR(sum.outageDuration, k * cfg.dt, 1e-12) << "step " << k;
    if (k * cfg.dt <= cfg.outageTimeout + 1e-9) {
      const vpColVector um = measured.computeControlLawFromBearing(n, r, v_W, kLevel);
      EXPECT_EQ(sum.status, vpServoNMPCSummary::STATUS_OUTAGE_PROPAGATED) << "step " << k;
      for (unsigned int i = 0; i < 4; ++i)
        EXPECT_NEAR(up[i], um[i], 1e-9) << "step " << k << " input " << i;
    } else {
      EXPECT_EQ(sum.status, vpServoNMPCSummary::STATUS_HOVER) << "step " << k;
      const vpColVector uh = hover.computeSafeHover(v_W, kLevel);
      for (unsigned int i = 0; i < 4; ++i)
        EXPECT_NEAR(up[i], uh[i], 1e-12) << "step " << k << " input " << i;
    }
  }
}

// The safety-distance row keeps the camera beyond distanceMin + safetyDistanceMargin (1.15 m): a desired relative
// position inside that floor is refused, when the task is built and when p* is set later (the task unchanged), and
// accepted with the row off.
TEST(ServoNMPCSetters, DesiredRangeInsideTheSafetyFloorIsRefused)
{
  vpServoNMPCConfig close = nmpcTestConfig();
  close.desiredRelativePosition = vpColVector({1.2, 0.0, 0.0}); // camera range 1.1 m
  EXPECT_NO_THROW(close.validate());                            // each field is valid ...
  EXPECT_THROW(vpServoNMPC{close}, vpException);                // ... the task is not
  close.weightSafetyDistance = 0.0;
  EXPECT_NO_THROW(vpServoNMPC{close});

  vpServoNMPC task(nmpcTestConfig());
  const vpColVector before = task.getConfig().desiredRelativePosition;
  EXPECT_THROW(task.setDesiredRelativePosition(vpColVector({1.2, 0.0, 0.0})), vpException);
  EXPECT_EQ(task.getConfig().desiredRelativePosition, before);
  EXPECT_NO_THROW(task.setDesiredRelativePosition(vpColVector({1.3, 0.0, 0.0}))); // camera range 1.2 m
  vpMatrix horizon(task.getConfig().horizon, 3, 0.0);
  for (unsigned int k = 0; k < horizon.getRows(); ++k)
    horizon[k][0] = 2.0 - 0.05 * k; // approaches to 1.05 m (camera range 0.95 m)
  EXPECT_THROW(task.setDesiredRelativePositionHorizon(horizon), vpException);
  task.computeControlLawFromBearing(ahead(0.0, 0.0), 5.0, vpColVector({0.0, 0.0, 0.0}), kLevel);
  EXPECT_TRUE(task.getLastSolveSummary().status == vpServoNMPCSummary::STATUS_CONVERGED ||
              task.getLastSolveSummary().status == vpServoNMPCSummary::STATUS_ITERATION_LIMIT);
}
