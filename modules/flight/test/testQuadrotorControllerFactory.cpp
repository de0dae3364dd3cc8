/*
 * vpQuadrotorControllerFactory (the one place that builds the simulator's controllers) and its options, and
 * vpServoNMPCConfig::buildFrom() (the camera part of the NMPC configuration every program uses).
 * GPL-2.0-or-later.
 */
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/flight/vpQuadrotorControllerFactory.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/quadrotor/vpQuadrotorIbvsController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

namespace {
// The scenario of \p so with the target's velocity shared with the controllers (share_target_velocity = 1).
vpQuadrotorScenario sharingTargetVelocity(vpQuadrotorScenarioOptions so)
{
  so.simulation.shareTargetVelocity = true;
  return vpQuadrotorScenario(so);
}
} // namespace

TEST(QuadrotorControllerFactory, BuildsEachControllerFromTheScenario)
{
  const vpQuadrotorScenario sc = sharingTargetVelocity(vpQuadrotorScenarioOptions::gate());
  vpQuadrotorControllerOptions o;
  o.nmpc.task.horizon = 15;
  o.ibvs.lambdaZero = 3.0;
  for (const std::string &name : vpQuadrotorControllerFactory::names())
    EXPECT_EQ(vpQuadrotorControllerFactory::create(name, sc, o)->name(), name);
  // The NMPC is configured by makeConfig(sc, o.nmpc), the IBVS baseline by o.ibvs and the scenario's limits.
  const auto nmpc = vpQuadrotorControllerFactory::create("nmpc", sc, o);
  const auto *n = dynamic_cast<const vpQuadrotorNMPCController *>(nmpc.get());
  ASSERT_NE(n, nullptr);
  EXPECT_EQ(n->tracking().getTask().getConfig().horizon, 15u);
  EXPECT_EQ(n->tracking().getTask().getConfig().maxSolveTime, vpServoNMPCConfig().maxSolveTime);
  const auto ibvs = vpQuadrotorControllerFactory::create("ibvs", sc, o);
  const auto *b = dynamic_cast<const vpQuadrotorIbvsController *>(ibvs.get());
  ASSERT_NE(b, nullptr);
  EXPECT_TRUE(b->getGains().useTargetVelocity); // share_target_velocity = 1
  EXPECT_EQ(b->getGains().maxRate, sc.options().simulation.rateXYMax);
  EXPECT_EQ(b->getGains().lambdaZero, 3.0);
  EXPECT_THROW(vpQuadrotorControllerFactory::create("pid", sc), vpException);
}

TEST(QuadrotorControllerFactory, OptionsChangeOnlyWhatTheySay)
{
  const vpQuadrotorScenario sc = sharingTargetVelocity(vpQuadrotorScenarioOptions::moving());
  vpQuadrotorControllerOptions o;
  o.nmpc.task.maxSolveTime = 5.0;
  o.ibvsUseSharedTargetVelocity = false;
  const auto nmpc = vpQuadrotorControllerFactory::create("nmpc", sc, o);
  const vpServoNMPCConfig &cfg =
      dynamic_cast<const vpQuadrotorNMPCController &>(*nmpc).tracking().getTask().getConfig();
  EXPECT_EQ(cfg.maxSolveTime, 5.0);
  EXPECT_EQ(cfg.horizon, vpQuadrotorNMPCController::makeConfig(sc).task.horizon);
  const auto ibvs = vpQuadrotorControllerFactory::create("ibvs", sc, o);
  const vpQuadrotorIbvsGains &g = dynamic_cast<const vpQuadrotorIbvsController &>(*ibvs).getGains();
  EXPECT_FALSE(g.useTargetVelocity);
  EXPECT_EQ(g.lambdaZero, sc.ibvsGains().lambdaZero);
}

TEST(QuadrotorControllerFactory, ValidateRejectsBadOptions)
{
  const vpQuadrotorScenario sc("stationary");
  vpQuadrotorControllerOptions o;
  EXPECT_NO_THROW(o.validate());
  for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    o.nmpc.task.maxSolveTime = bad;
    EXPECT_THROW(o.validate(), vpException) << bad;
    EXPECT_THROW(vpQuadrotorControllerFactory::create("nmpc", sc, o), vpException) << bad;
  }
  // The safety distance of the distance constraint must be below r* (2 m): refused by both controllers' factory.
  vpQuadrotorControllerOptions d;
  d.nmpc.task.constraint = vpServoNMPCConfig::CONSTRAINT_DISTANCE;
  d.nmpc.task.distanceMin = 2.0;
  for (const std::string &name : vpQuadrotorControllerFactory::names())
    EXPECT_THROW(vpQuadrotorControllerFactory::create(name, sc, d), vpException) << name;
  d.nmpc.task.distanceMin = 1.5;
  EXPECT_NO_THROW(vpQuadrotorControllerFactory::create("nmpc", sc, d));
  vpQuadrotorControllerOptions g;
  g.ibvs.maxTilt = 1.5; // 86 deg
  EXPECT_THROW(vpQuadrotorControllerFactory::create("ibvs", sc, g), vpException);
  vpQuadrotorControllerOptions e;
  e.nmpc.estimator.tau = 0.0;
  EXPECT_THROW(vpQuadrotorControllerFactory::create("nmpc", sc, e), vpException);
}

TEST(ServoNMPCConfigBuildFrom, DesiredPositionPutsTheCameraAtTheDesiredRange)
{
  // The camera 0.1 m ahead of the body origin, tilted by 10 deg (the simulated camera of the scenario).
  const vpQuadrotorScenario sc("stationary");
  vpQuadrotorScenario tilted(sc);
  tilted.options().camera.tiltDeg = 10;
  const vpHomogeneousMatrix bMc = tilted.makeCamera().get_bMc();
  vpServoNMPCConfig cfg;
  cfg.buildFrom(sc.cameraParameters(), bMc, 100, 600, 80, 400, 3.0);
  EXPECT_EQ(cfg.boundUMin, 100);
  EXPECT_EQ(cfg.boundVMax, 400);
  EXPECT_EQ(cfg.cam.get_px(), sc.cameraParameters().get_px());
  // Independent geometry: a target on the body's forward axis, r* from the camera origin, is at p* from the body
  // origin exactly when p* = (r* + p_BC,x, 0, 0) and the camera sits on that axis.
  const vpColVector p_BC = vpColVector(bMc.getTranslationVector());
  EXPECT_NEAR(cfg.p_BC[0], p_BC[0], 0);
  EXPECT_NEAR(cfg.desiredRelativePosition[0], 3.0 + p_BC[0], 1e-15);
  EXPECT_EQ(cfg.desiredRelativePosition[1], 0.0);
  const vpColVector target{3.0 + p_BC[0], 0.0, 0.0}; // body frame (level, yaw 0: world-aligned)
  EXPECT_NEAR((target - p_BC).frobeniusNorm(), 3.0, 1e-12);
  // The solver sees that target at p*: its position objective is then zero.
  vpNMPCSolver solver(cfg);
  const vpColVector c = cfg.R_BC.t() * (target - cfg.p_BC);
  solver.setState(c / c.frobeniusNorm(), c.frobeniusNorm(), vpColVector(3, 0.0), vpQuaternionVector(0, 0, 0, 1));
  EXPECT_NEAR((solver.getRelativePosition() - cfg.desiredRelativePosition).frobeniusNorm(), 0.0, 1e-12);
}

TEST(ServoNMPCConfigBuildFrom, InvalidInputThrowsAndLeavesTheConfigurationUnchanged)
{
  const vpQuadrotorScenario sc("stationary");
  const vpHomogeneousMatrix bMc = sc.makeCamera().get_bMc();
  vpServoNMPCConfig cfg;
  const vpServoNMPCConfig before = cfg;
  EXPECT_THROW(cfg.buildFrom(sc.cameraParameters(), bMc, 100, 600, 80, 400, 0.0), vpException);
  EXPECT_THROW(cfg.buildFrom(sc.cameraParameters(), bMc, 100, 600, 80, 400, std::nan("")), vpException);
  EXPECT_THROW(cfg.buildFrom(sc.cameraParameters(), bMc, 600, 100, 80, 400, 2.0), vpException); // empty bound
  EXPECT_EQ(cfg.boundUMin, before.boundUMin);
  EXPECT_EQ(cfg.desiredRelativePosition, before.desiredRelativePosition);
  EXPECT_EQ(cfg.p_BC, before.p_BC);
}
