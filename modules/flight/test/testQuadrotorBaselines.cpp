/*
 * The baselines of the NMPC next to the classical IBVS: the IBVS fed the target estimate (vpQuadrotorIbvsEstController)
 * and the cascaded follow controller (vpQuadrotorFollowController): flights, option checks, actuation limits.
 * GPL-2.0-or-later.
 */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/flight/vpQuadrotorControllerFactory.h>
#include <visp3/flight/vpQuadrotorFollowController.h>
#include <visp3/flight/vpQuadrotorIbvsEstController.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

namespace {
//! Passes every command of \e inner through and records how far it goes, against the limits of the scenario.
class vpCommandChecker : public vpQuadrotorController
{
public:
  vpCommandChecker(vpQuadrotorController &inner, const vpQuadrotorSimulationOptions &limits)
      : m_inner(inner), m_limits(limits)
  {
  }
  vpColVector computeCommand(const vpQuadrotorObservation &obs, double t) override
  {
    const vpColVector u = m_inner.computeCommand(obs, t);
    ++steps;
    if (u.size() != 4 || !std::isfinite(u.sumSquare())) {
      ++nonFinite;
      return u;
    }
    if (u[0] < 0.0 || u[0] > m_limits.thrustMax || std::fabs(u[1]) > m_limits.rateXYMax ||
        std::fabs(u[2]) > m_limits.rateXYMax || std::fabs(u[3]) > m_limits.rateZMax)
      ++outside;
    maxThrust = std::max(maxThrust, u[0]);
    maxRateXY = std::max({maxRateXY, std::fabs(u[1]), std::fabs(u[2])});
    maxRateZ = std::max(maxRateZ, std::fabs(u[3]));
    return u;
  }
  bool lastSolveOk() const override { return m_inner.lastSolveOk(); }
  std::string name() const override { return m_inner.name(); }
  void reset() override { m_inner.reset(); }

  int steps = 0, nonFinite = 0, outside = 0;
  double maxThrust = 0.0, maxRateXY = 0.0, maxRateZ = 0.0;

private:
  vpQuadrotorController &m_inner;
  vpQuadrotorSimulationOptions m_limits;
};

vpFlightMetrics fly(const std::string &controller, const std::string &scenario)
{
  const vpQuadrotorScenario sc(scenario);
  std::unique_ptr<vpQuadrotorController> c = vpQuadrotorControllerFactory::create(controller, sc);
  const vpFlightMetrics m = sc.metrics(sc.run(*c));
  std::printf("%s / %s: visible %.3f, in bound %.3f, range error mean %.3f m, final %.3f m, min range %.2f m\n",
              controller.c_str(), scenario.c_str(), m.visibleFraction, m.inBoundFraction, m.rangeErrorMean,
              m.finalRangeError, m.minRange);
  return m;
}

//! The message of the vpException \e f throws ("" if none).
std::string thrownMessage(const std::function<void()> &f)
{
  try {
    f();
  } catch (const vpException &e) {
    return e.getStringMessage();
  }
  return "";
}
} // namespace

// The stationary target 18 m ahead (r* = 2 m), no noise: both baselines approach, brake and hold the standoff
// (measured with the tuned gains: visible 1.000 for both, final range error 0.000 m ibvs-est and 0.005 m follow, min
// range 2.00 m for both).
TEST(QuadrotorBaselines, FlyTheStationaryTarget)
{
  for (const std::string name : {"ibvs-est", "follow"}) {
    const vpFlightMetrics m = fly(name, "stationary");
    EXPECT_EQ(m.nanCommands, 0) << name;
    EXPECT_GE(m.visibleFraction, 0.99) << name; // the target ahead all the way: the yaw loop keeps facing it
    EXPECT_LT(m.finalRangeError, 0.05) << name; // a stationary target is held exactly (no steady-state error)
    EXPECT_GT(m.minRange, 1.0) << name;         // the braking approach does not dive into the target
  }
}

// The gate (a target reversing at 2 m/s every 2.4 s towards and away from the vehicle), no noise: both baselines
// follow it with the estimator's velocity (and acceleration) without collision, and hold the standoff better than the
// IBVS with its differentiated-error term (range error mean 0.41 m, min range 0.82 m). Measured with the tuned gains:
// visible 1.000 for both, range error mean 0.227 m ibvs-est and 0.105 m follow, min range 1.00 m and 0.80 m.
TEST(QuadrotorBaselines, FlyTheGate)
{
  for (const std::string name : {"ibvs-est", "follow"}) {
    const vpFlightMetrics m = fly(name, "gate");
    EXPECT_EQ(m.nanCommands, 0) << name;
    EXPECT_GE(m.visibleFraction, 0.99) << name; // the campaign's success threshold
    EXPECT_LT(m.rangeErrorMean, 0.35) << name;  // below the IBVS's 0.41 m
    EXPECT_GT(m.minRange, 0.6) << name;         // no collision (campaign threshold 0.3 m), a margin of 2x
  }
}

// Every command within the scenario's thrust and body-rate limits (the independent truth: the scenario options the
// simulator clamps to), with limits tight enough that the controllers reach them on the gate.
TEST(QuadrotorBaselines, CommandsRespectTheActuationLimits)
{
  vpQuadrotorScenarioOptions so = vpQuadrotorScenarioOptions::gate();
  so.simulation.thrustMax = 12.0;
  so.simulation.rateXYMax = 1.0;
  so.simulation.rateZMax = 0.5;
  so.camera.pixelNoise = 1.0;
  so.camera.rangeNoise = 0.03;
  so.simulation.duration = 10.0;
  const vpQuadrotorScenario sc(so);
  for (const std::string &name : {std::string("ibvs-est"), std::string("follow")}) {
    std::unique_ptr<vpQuadrotorController> c = vpQuadrotorControllerFactory::create(name, sc);
    vpCommandChecker check(*c, so.simulation);
    const std::vector<vpFlightRecord> log = sc.run(check);
    // The checker saw every command of the flight: one per control step of the 10 s.
    EXPECT_EQ(static_cast<size_t>(check.steps), log.size()) << name;
    EXPECT_EQ(check.steps, static_cast<int>(std::lround(so.simulation.duration / sc.dt()))) << name;
    EXPECT_EQ(check.nonFinite, 0) << name;
    EXPECT_EQ(check.outside, 0) << name;
    // The limits bind (the check is not vacuous): the rates reach them.
    EXPECT_DOUBLE_EQ(check.maxRateXY, so.simulation.rateXYMax) << name;
    EXPECT_LE(check.maxThrust, so.simulation.thrustMax) << name;
  }
}

TEST(QuadrotorBaselines, BadOptionsAreRefusedNamingTheField)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW(vpQuadrotorFollowOptions().validate());
  EXPECT_NO_THROW(vpQuadrotorIbvsEstOptions().validate());
  struct Case
  {
    const char *field;
    std::function<void(vpQuadrotorControllerOptions &)> spoil;
  };
  const Case cases[] = {
      {"positionGain", [](vpQuadrotorControllerOptions &o) { o.follow.positionGain = 0.0; }},
      {"maxApproachSpeed", [nan](vpQuadrotorControllerOptions &o) { o.follow.maxApproachSpeed = nan; }},
      {"velocityGain", [](vpQuadrotorControllerOptions &o) { o.follow.velocityGain = -1.0; }},
      {"accelerationFeedForward", [](vpQuadrotorControllerOptions &o) { o.follow.accelerationFeedForward = 1.5; }},
      {"maxTilt", [](vpQuadrotorControllerOptions &o) { o.follow.maxTilt = 1.5; }}, // 86 deg
      {"attitudeGain", [](vpQuadrotorControllerOptions &o) { o.follow.attitudeGain = INFINITY; }},
      {"yawGain", [](vpQuadrotorControllerOptions &o) { o.follow.yawGain = 0.0; }},
      {"holdTimeout", [](vpQuadrotorControllerOptions &o) { o.follow.holdTimeout = -0.1; }},
      {"lambdaZero", [](vpQuadrotorControllerOptions &o) { o.ibvsEst.lambdaZero = 0.0; }},
      {"lambdaInfinity", [nan](vpQuadrotorControllerOptions &o) { o.ibvsEst.lambdaInfinity = nan; }},
      {"lambdaSlope", [](vpQuadrotorControllerOptions &o) { o.ibvsEst.lambdaSlope = -5.0; }},
      {"velocityGain", [](vpQuadrotorControllerOptions &o) { o.ibvsEst.velocityGain = 0.0; }},
      {"maxTilt", [](vpQuadrotorControllerOptions &o) { o.ibvsEst.maxTilt = 0.0; }},
      {"maxSpeed", [](vpQuadrotorControllerOptions &o) { o.ibvsEst.maxSpeed = 1e9; }},
      {"holdTimeout", [nan](vpQuadrotorControllerOptions &o) { o.ibvsEst.holdTimeout = nan; }},
  };
  const vpQuadrotorScenario sc("gate");
  for (const Case &k : cases) {
    vpQuadrotorControllerOptions o;
    k.spoil(o);
    const std::string msg = thrownMessage([&o] { o.validate(); });
    EXPECT_NE(msg.find(k.field), std::string::npos) << k.field << ": \"" << msg << "\"";
    for (const std::string &name : {std::string("ibvs-est"), std::string("follow")}) {
      if ((name == "follow") == (msg.find("vpQuadrotorFollowOptions") != std::string::npos)) {
        EXPECT_NE(thrownMessage([&] { vpQuadrotorControllerFactory::create(name, sc, o); }).find(k.field),
                  std::string::npos)
            << name << " " << k.field;
      }
    }
  }
  // The classes check their options themselves too.
  vpQuadrotorFollowOptions f;
  f.positionGain = nan;
  EXPECT_NE(thrownMessage([&] { vpQuadrotorFollowController c(sc, f); }).find("positionGain"), std::string::npos);
  vpQuadrotorIbvsEstOptions e;
  e.velocityGain = nan;
  EXPECT_NE(thrownMessage([&] { vpQuadrotorIbvsEstController c(sc, e); }).find("velocityGain"), std::string::npos);
}

// A non-finite vehicle state is refused (vpException), the controller keeps its state and flies on.
TEST(QuadrotorBaselines, NonFiniteObservationIsRefused)
{
  const vpQuadrotorScenario sc("gate");
  for (const std::string &name : {std::string("ibvs-est"), std::string("follow")}) {
    std::unique_ptr<vpQuadrotorController> c = vpQuadrotorControllerFactory::create(name, sc);
    vpQuadrotorObservation obs;
    obs.v_W = vpColVector(3, 0.0);
    obs.q_WB = vpQuaternionVector(0, 0, 0, 1);
    obs.measurementValid = true;
    obs.bearing = vpColVector({0.0, 0.0, 1.0});
    obs.range = 4.0;
    const vpColVector u0 = c->computeCommand(obs, 0.0);
    EXPECT_TRUE(std::isfinite(u0.sumSquare())) << name;
    vpQuadrotorObservation bad = obs;
    bad.v_W[1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(c->computeCommand(bad, 0.05), vpException) << name;
    bad = obs;
    bad.q_WB = vpQuaternionVector(0, 0, 0, 0);
    EXPECT_THROW(c->computeCommand(bad, 0.05), vpException) << name;
    const vpColVector u1 = c->computeCommand(obs, 0.05);
    EXPECT_TRUE(std::isfinite(u1.sumSquare())) << name;
  }
}

// ibvs-est feeds the estimator's target velocity forward, nothing else: after a flight after the moving S path the
// feed-forward is the estimate, and before any measurement it is zero.
TEST(QuadrotorBaselines, IbvsEstFeedsTheEstimatedTargetVelocity)
{
  vpQuadrotorScenarioOptions so = vpQuadrotorScenarioOptions::moving();
  so.simulation.duration = 6.0;
  const vpQuadrotorScenario sc(so);
  vpQuadrotorIbvsEstController c(sc);
  EXPECT_EQ(c.getTargetVelocityFeedForward().frobeniusNorm(), 0.0);
  EXPECT_FALSE(c.ibvs().getGains().compensateTargetMotion);
  EXPECT_TRUE(c.ibvs().getGains().useTargetVelocity);
  EXPECT_EQ(c.ibvs().getGains().maxRate, so.simulation.rateXYMax);
  sc.run(c);
  ASSERT_TRUE(c.estimator().isTrustworthy());
  const vpColVector ff = c.getTargetVelocityFeedForward(), vT = c.estimator().getTargetVelocity();
  EXPECT_LT((ff - vT).frobeniusNorm(), 1e-12);
  EXPECT_GT(ff.frobeniusNorm(), 1.0); // the S path moves at 3.6 m/s
}
