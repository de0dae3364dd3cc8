// Offset-free tracking (vpServoNMPCConfig::disturbanceTimeConstant) against the truth simulator whose vehicle is not
// the nominal one: the thrust reaches it scaled by a gain (a mass or thrust constant a few percent off), its drag is
// larger. Truth: the simulator's own state, and the unmodelled acceleration it applies.
#include <visp3/nmpc/vpNMPCSolver.h>
#include <visp3/nmpc/vpServoNMPC.h>
#include <visp3/quadrotor/vpQuadrotorParameters.h>
#include <visp3/quadrotor/vpQuadrotorSimulator.h>
#include <visp3/vs/vpServoException.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace {
const vpRotationMatrix R_BC{0, 0, 1, -1, 0, 0, 0, -1, 0};
const vpColVector p_BC{0.1, 0.0, 0.0};

struct HoverResult
{
  double altitudeError = 0; // mean |z - z_T| over the last 3 s (the target is level with the start)
  double rangeError = 0;    // mean |r - r*| over the last 3 s
  vpColVector disturbance;  // the task's final estimate
};

// Approach a target 6 m ahead and hold r* = 2 m, 12 s, with the truth vehicle's thrust scaled by thrustGain.
HoverResult fly(double thrustGain, double dragScale, double tau)
{
  const vpColVector pT{6.0, 0.0, 1.5};
  vpQuadrotorParameters truth;
  truth.thrustGain = thrustGain;
  truth.dragCoefficients *= dragScale;
  vpQuadrotorSimulator sim(truth);
  sim.setState(vpQuadrotorState::atRest(0, 0, 1.5, 0));
  vpServoNMPCConfig cfg;
  cfg.maxSolveTime = 1.0; // no dependence on the machine load
  cfg.drag = vpQuadrotorParameters().dragCoefficients;
  cfg.disturbanceTimeConstant = tau;
  vpServoNMPC task(cfg);
  task.setDesiredRelativePosition(vpColVector{2.1, 0.0, 0.0});
  HoverResult res;
  const int steps = 240, tail = 60;
  for (int i = 0; i < steps; ++i) {
    const vpQuadrotorState x = sim.getState();
    const vpColVector c = R_BC.t() * (x.wRb().t() * (pT - x.p_W) - p_BC);
    const double r = c.frobeniusNorm();
    const vpColVector u = task.computeControlLawFromBearing(c / r, r, x.v_W, x.q_WB);
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_TRUE(std::isfinite(u[j]));
    if (i >= steps - tail) {
      res.altitudeError += std::abs(x.p_W[2] - pT[2]) / tail;
      res.rangeError += std::abs(r - 2.0) / tail;
    }
    sim.step(u, cfg.dt);
  }
  res.disturbance = task.getSolver().getDisturbanceAcceleration();
  return res;
}
} // namespace

TEST(NMPCDisturbance, WeakThrustLeavesAnAltitudeOffsetThatTheEstimateRemoves)
{
  // 15 % less thrust than commanded: hovering takes the command c = g / 0.85, of which 15 % (1.73 m/s^2) is missing.
  const HoverResult off = fly(0.85, 1.0, 0.0);
  const HoverResult on = fly(0.85, 1.0, 1.0);
  std::cout << "thrust gain 0.85: altitude error " << off.altitudeError << " m without, " << on.altitudeError
            << " m with the estimate (" << on.disturbance[0] << ", " << on.disturbance[1] << ", " << on.disturbance[2]
            << ") m/s^2; range error " << off.rangeError << " / " << on.rangeError << " m" << std::endl;
  // Measured: altitude error 0.102 m without, 3e-4 m with; horizontal estimate 2e-4 m/s^2; range error 0.020 m without,
  // 9e-4 m with. The bounds: the offset removed to 30 % at least, 0.1 m/s^2 (1 % of g) of horizontal estimate, no
  // range error added beyond 0.02 m.
  EXPECT_GT(off.altitudeError, 0.05); // the premise: the nominal model leaves an offset
  EXPECT_LT(on.altitudeError, 0.3 * off.altitudeError);
  // The estimate is the missing specific force at hover, -(1 - 0.85) g / 0.85 vertically, about nothing horizontally.
  EXPECT_NEAR(on.disturbance[2], -0.15 * vpStandardGravity / 0.85, 0.1);
  EXPECT_LT(std::hypot(on.disturbance[0], on.disturbance[1]), 0.1);
  EXPECT_LT(on.rangeError, off.rangeError + 0.02);
}

TEST(NMPCDisturbance, NominalVehicleEstimatesAlmostNothingAndFliesAsBefore)
{
  const HoverResult off = fly(1.0, 1.0, 0.0);
  const HoverResult on = fly(1.0, 1.0, 1.0);
  std::cout << "nominal: estimate (" << on.disturbance[0] << ", " << on.disturbance[1] << ", " << on.disturbance[2]
            << ") m/s^2, range error " << off.rangeError << " / " << on.rangeError << " m" << std::endl;
  // Measured: estimate 1.3e-6 m/s^2; range error 0.0013 m without, 0.0022 m with; altitude error 1.2e-4 m with. The
  // bounds: 0.2 m/s^2 (2 % of g) of spurious estimate, 0.02 m added to either error.
  EXPECT_LT(on.disturbance.frobeniusNorm(), 0.2);
  EXPECT_LT(on.rangeError, off.rangeError + 0.02);
  EXPECT_LT(on.altitudeError, off.altitudeError + 0.02);
}

TEST(NMPCDisturbance, BadSettingsAndValuesAreRefused)
{
  vpServoNMPCConfig c;
  c.disturbanceTimeConstant = -1;
  EXPECT_THROW(c.validate(), vpServoException);
  c.disturbanceTimeConstant = 1;
  c.disturbanceMax = 0;
  EXPECT_THROW(c.validate(), vpServoException);
  c.disturbanceMax = std::nan("");
  EXPECT_THROW(c.validate(), vpServoException);
  vpNMPCSolver solver;
  EXPECT_THROW(solver.setDisturbanceAcceleration(vpColVector(2, 0.0)), vpServoException);
  EXPECT_THROW(solver.setDisturbanceAcceleration(vpColVector{0, 0, std::nan("")}), vpServoException);
  EXPECT_THROW(solver.setDisturbanceAcceleration(vpColVector{0, 0, 20}), vpServoException);
  EXPECT_EQ(solver.getDisturbanceAcceleration().frobeniusNorm(), 0.0); // unchanged by the refused calls
}
