// Classical IBVS baseline in closed loop on the simulator (shortened stationary approach) and its failure handling.
#include <cmath>

#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/quadrotor/vpQuadrotorIbvsController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

namespace {
// The stationary scenario with the target at 8 m and 8 s of flight.
vpQuadrotorScenarioOptions shortenedStationary()
{
  vpQuadrotorScenarioOptions o = vpQuadrotorScenarioOptions::stationary();
  o.target.x = 8;
  o.simulation.duration = 8;
  return o;
}
} // namespace

TEST(QuadrotorIbvs, ReachesStandoffOnShortenedStationaryScenario)
{
  const vpQuadrotorScenario sc(shortenedStationary());
  vpQuadrotorIbvsController ibvs(sc.makeCamera().get_bMc(), sc.rStar(), sc.ibvsGains());
  const std::vector<vpFlightRecord> log = sc.run(ibvs);
  const vpFlightMetrics m = sc.metrics(log);
  EXPECT_NEAR(log.front().trueRange, 7.9, 1e-9);
  EXPECT_LT(m.finalRangeError, 0.1);
  EXPECT_GT(m.minRange, 1.0); // no collision
  EXPECT_EQ(m.nanCommands, 0);
  EXPECT_GT(m.visibleFraction, 0.8);
  EXPECT_NEAR(log.back().p[1], 0.0, 0.05); // stays on the line of sight
  EXPECT_NEAR(log.back().p[2], 1.0, 0.05);
}

TEST(QuadrotorIbvs, ReducesRangeErrorWithNoisyDelayedMeasurements)
{
  vpQuadrotorScenarioOptions o = shortenedStationary();
  o.camera.pixelNoise = 1;
  o.camera.rangeNoise = 0.03;
  o.camera.dropout = 0.1;
  o.camera.latencySteps = 1;
  const vpQuadrotorScenario sc(o);
  vpQuadrotorIbvsController ibvs(sc.makeCamera().get_bMc(), sc.rStar(), sc.ibvsGains());
  const vpFlightMetrics m = sc.metrics(sc.run(ibvs));
  EXPECT_LT(m.finalRangeError, 0.5);
  EXPECT_EQ(m.nanCommands, 0);
}

TEST(QuadrotorIbvs, HoversWithoutMeasurementAndRejectsNaN)
{
  vpHomogeneousMatrix bMc;
  vpQuadrotorIbvsController ibvs(bMc, 2.0);
  vpQuadrotorObservation obs; // no measurement, at rest, level
  const vpColVector u = ibvs.computeCommand(obs, 0.0);
  EXPECT_NEAR(u[0], vpStandardGravity, 1e-9);
  for (unsigned int i = 1; i < 4; ++i)
    EXPECT_NEAR(u[i], 0.0, 1e-12);
  EXPECT_FALSE(ibvs.lastSolveOk());
  obs.v_W[0] = NAN;
  EXPECT_THROW(ibvs.computeCommand(obs, 0.05), vpException);
  EXPECT_THROW(vpQuadrotorIbvsController(bMc, 0.0), vpException);
}

TEST(QuadrotorIbvs, TargetToTheLeftYawsLeftAndFarTargetFliesForward)
{
  vpQuadrotorScenario sc("stationary");
  vpQuadrotorIbvsController ibvs(sc.makeCamera().get_bMc(), 2.0);
  vpQuadrotorObservation obs;
  obs.measurementValid = true;
  obs.range = 10.0;
  // Bearing to the left in the camera (x_C = -y_B): negative x.
  obs.bearing[0] = -0.3;
  obs.bearing[2] = std::sqrt(1 - 0.09);
  ibvs.computeCommand(obs, 0.0);
  EXPECT_TRUE(ibvs.lastSolveOk());
  EXPECT_GT(ibvs.getYawRateReference(), 0.0);     // yaw left (positive about z_W)
  EXPECT_GT(ibvs.getVelocityReference()[0], 1.0); // approach
}

TEST(QuadrotorIbvs, TargetMotionCompensationReducesTrackingLag)
{
  // On the S path a proportional servo lags the target; the estimated error-drift term must reduce that lag.
  auto finalError = [](bool compensate) {
    vpQuadrotorScenarioOptions o = vpQuadrotorScenarioOptions::moving();
    o.simulation.duration = 8;
    const vpQuadrotorScenario sc(o);
    vpQuadrotorIbvsGains gains;
    gains.compensateTargetMotion = compensate;
    vpQuadrotorIbvsController ibvs(sc.makeCamera().get_bMc(), sc.rStar(), sc.ibvsGains(gains));
    return sc.metrics(sc.run(ibvs)).finalRangeError;
  };
  const double with = finalError(true), without = finalError(false);
  EXPECT_LT(with, 0.5 * without);
  EXPECT_GT(without, 1.0); // the plain law really lags (otherwise the comparison is empty)
}
