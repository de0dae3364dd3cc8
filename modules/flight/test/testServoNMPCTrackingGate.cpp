/*
 * vpServoNMPCTracking composed by hand, as a user's loop does (the library defaults plus the camera and vehicle
 * fields), against the scenario runner's controller on the gate. GPL-2.0-or-later.
 */
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <visp3/flight/vpQuadrotorControllerFactory.h>
#include <visp3/flight/vpQuadrotorNMPCController.h>
#include <visp3/nmpc/vpServoNMPCTracking.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

namespace {
// A user's loop: one call per frame, with the detection or without one.
class HandLoop : public vpQuadrotorController
{
public:
  explicit HandLoop(const vpServoNMPCTrackingConfig &cfg) : m_tracking(cfg) {}
  vpColVector computeCommand(const vpQuadrotorObservation &obs, double) override
  {
    if (obs.measurementValid) // the detector's bearing (camera frame) and range
      return m_tracking.computeControlLawFromBearing(obs.bearing, obs.range, obs.v_W, obs.q_WB);
    return m_tracking.computeControlLawWithoutMeasurement(obs.v_W, obs.q_WB);
  }
  bool lastSolveOk() const override { return m_tracking.lastSolveOk(); }
  bool lastSolveUsedFallback() const override { return m_tracking.getLastSolveSummary().ceresFallback; }
  std::string name() const override { return "hand"; }
  void reset() override { m_tracking.reset(); }

private:
  vpServoNMPCTracking m_tracking;
};

// metrics.json without the wall-time fields.
nlohmann::json behaviour(const vpFlightMetrics &m)
{
  nlohmann::json j = nlohmann::json::parse(m.toJson());
  j.erase("solve_ms_median");
  j.erase("solve_ms_p99");
  return j;
}
} // namespace

TEST(ServoNMPCTracking, HandComposedLoopFliesTheGateAsTheRunner)
{
  const vpQuadrotorScenario gate("gate");
  const vpCameraSensorModel camera = gate.makeCamera();
  const vpQuadrotorParameters vehicle = gate.vehicleParameters();

  // By hand: the library defaults, this camera (bound 557 x 336 px centred on the principal point, r* = 2 m,
  // 20 Hz), this vehicle (drag, body-rate loop lag) and this detector's noise.
  vpServoNMPCTrackingConfig cfg;
  cfg.buildFrom(gate.cameraParameters(), camera.get_bMc(), 376.0 - 278.5, 376.0 + 278.5, 240.0 - 168.0, 240.0 + 168.0,
                2.0, 0.05);
  cfg.task.drag = vehicle.dragCoefficients;
  cfg.task.actuationDelay = std::min(0.05, 1.0 / vehicle.rateKp[1]);
  cfg.estimator.pixelNoise = 0.5;
  cfg.estimator.rangeNoise = 0.005;
  cfg.task.maxSolveTime = 1e3; // both flights uncapped: independent of the machine load
  HandLoop hand(cfg);
  const vpFlightMetrics mHand = gate.metrics(gate.run(hand));

  // The runner's controller, uncapped as well.
  vpQuadrotorControllerOptions o;
  o.nmpc.task.maxSolveTime = 1e3;
  const std::unique_ptr<vpQuadrotorController> runner = vpQuadrotorControllerFactory::create("nmpc", gate, o);
  const vpFlightMetrics mRunner = gate.metrics(gate.run(*runner));

  std::cout << "hand-composed: " << mHand.toJson() << "\nrunner:        " << mRunner.toJson() << std::endl;
  EXPECT_EQ(behaviour(mHand), behaviour(mRunner));
  // The flight itself meets the gate's tracking targets (doc/simulator.md): second-half mean |r - r*| <= 0.25 m,
  // min range >= 1.5 m, the target always in the image (measured uncapped: 0.181 m, 1.58 m, 1.000).
  EXPECT_LE(mHand.rangeErrorMean, 0.25);
  EXPECT_GE(mHand.minRange, 1.5);
  EXPECT_GE(mHand.visibleFraction, 1.0);
  EXPECT_EQ(mHand.nanCommands, 0);
}
