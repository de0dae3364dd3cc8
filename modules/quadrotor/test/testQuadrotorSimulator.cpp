// Physics of the truth simulator against closed-form references (hover, free fall, constant-rate rotation,
// saturations, drag dissipation) and determinism of a full scenario.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/quadrotor/vpQuadrotorIbvsController.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

#include <limits>
#include <visp3/quadrotor/vpQuadrotorSimulator.h>

namespace {
vpColVector cmd(double c, double wx, double wy, double wz)
{
  vpColVector u(4);
  u[0] = c;
  u[1] = wx;
  u[2] = wy;
  u[3] = wz;
  return u;
}

// Angle of the rotation A^T B.
double angleBetween(const vpRotationMatrix &A, const vpRotationMatrix &B)
{
  const vpThetaUVector tu(A.t() * B);
  return std::sqrt(tu.sumSquare());
}
} // namespace

TEST(QuadrotorSimulator, HoverHoldsAltitude)
{
  vpQuadrotorSimulator sim;
  sim.setState(vpQuadrotorState::atRest(1.0, -2.0, 1.5, 0.7));
  for (int k = 0; k < 100; ++k)
    sim.step(cmd(vpStandardGravity, 0, 0, 0), 0.05);
  const vpQuadrotorState s = sim.getState();
  EXPECT_NEAR(s.p_W[0], 1.0, 1e-9);
  EXPECT_NEAR(s.p_W[1], -2.0, 1e-9);
  EXPECT_NEAR(s.p_W[2], 1.5, 1e-9);
  EXPECT_NEAR(sim.getTime(), 5.0, 1e-9);
  EXPECT_NEAR(s.rollPitchYaw()[2], 0.7, 1e-9);
}

TEST(QuadrotorSimulator, HoverThrustBelowGravityDescends)
{
  vpQuadrotorSimulator sim;
  sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  for (int k = 0; k < 20; ++k)
    sim.step(cmd(9.0, 0, 0, 0), 0.05);
  EXPECT_LT(sim.getState().p_W[2], 1.0 - 0.1);
}

TEST(QuadrotorSimulator, FreeFallMatchesParabola)
{
  vpQuadrotorParameters p;
  p.dragCoefficients = 0.0;
  vpQuadrotorSimulator sim(p);
  vpQuadrotorState s0 = vpQuadrotorState::atRest(0, 0, 10, 0);
  s0.thrust = 0.0;
  s0.v_W[0] = 1.0; // horizontal velocity is kept without drag
  sim.setState(s0);
  for (int k = 0; k < 20; ++k)
    sim.step(cmd(0.0, 0, 0, 0), 0.05);
  const vpQuadrotorState s = sim.getState();
  EXPECT_NEAR(s.p_W[2], 10.0 - 0.5 * vpStandardGravity * 1.0, 1e-9);
  EXPECT_NEAR(s.v_W[2], -vpStandardGravity, 1e-9);
  EXPECT_NEAR(s.p_W[0], 1.0, 1e-9);
}

TEST(QuadrotorSimulator, ConstantRateFromSteadyStateIsExponential)
{
  // Already rotating at w with the gyroscopic torque applied: R(t) = R(0) Exp(w t) exactly.
  vpQuadrotorParameters p;
  vpQuadrotorSimulator sim(p);
  vpQuadrotorState s0 = vpQuadrotorState::atRest(0, 0, 1, 0.3);
  const double w[3] = {0.8, -0.5, 1.2};
  for (unsigned int i = 0; i < 3; ++i)
    s0.w_B[i] = w[i];
  // torque = w x J w
  const double J[3] = {p.inertia[0], p.inertia[1], p.inertia[2]};
  s0.torque_B[0] = w[1] * J[2] * w[2] - w[2] * J[1] * w[1];
  s0.torque_B[1] = w[2] * J[0] * w[0] - w[0] * J[2] * w[2];
  s0.torque_B[2] = w[0] * J[1] * w[1] - w[1] * J[0] * w[0];
  sim.setState(s0);
  const vpRotationMatrix R0 = s0.wRb();
  const double T = 1.7;
  for (int k = 0; k < 34; ++k)
    sim.step(cmd(vpStandardGravity, w[0], w[1], w[2]), 0.05);
  const vpRotationMatrix expected = R0 * vpRotationMatrix(vpThetaUVector(w[0] * T, w[1] * T, w[2] * T));
  EXPECT_LT(angleBetween(expected, sim.getState().wRb()), 1e-9);
}

TEST(QuadrotorSimulator, ConstantRateCommandFromRestIntegratesToExponential)
{
  // From rest the PID brings the rate to the command; afterwards the rotation over [t1, t2] is Exp(w (t2 - t1)).
  vpQuadrotorSimulator sim;
  sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  const double w[3] = {0.6, 0.4, -0.9};
  for (int k = 0; k < 30; ++k)
    sim.step(cmd(vpStandardGravity, w[0], w[1], w[2]), 0.05);
  const vpQuadrotorState s1 = sim.getState();
  for (unsigned int i = 0; i < 3; ++i)
    EXPECT_NEAR(s1.w_B[i], w[i], 1e-3) << "axis " << i;
  for (int k = 0; k < 20; ++k)
    sim.step(cmd(vpStandardGravity, w[0], w[1], w[2]), 0.05);
  const vpRotationMatrix expected = s1.wRb() * vpRotationMatrix(vpThetaUVector(w[0], w[1], w[2]));
  EXPECT_LT(angleBetween(expected, sim.getState().wRb()), 1e-3);
  // And the rate PID converges fast: it is within 10 % of the command after 0.15 s.
  vpQuadrotorSimulator sim2;
  sim2.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  for (int k = 0; k < 3; ++k)
    sim2.step(cmd(vpStandardGravity, 1.0, 0, 0), 0.05);
  EXPECT_NEAR(sim2.getState().w_B[0], 1.0, 0.1);
}

TEST(QuadrotorSimulator, ThrustAndRateSaturate)
{
  vpQuadrotorParameters p;
  p.dragCoefficients = 0.0;
  vpQuadrotorSimulator sim(p);
  sim.setState(vpQuadrotorState::atRest(0, 0, 0, 0));
  for (int k = 0; k < 20; ++k)
    sim.step(cmd(1000.0, 0, 0, 100.0), 0.05);
  const vpQuadrotorState s = sim.getState();
  // Vertical speed bounded by the maximum thrust, and close to it (thrust lag 0.03 s).
  const double vMax = (p.thrustMax - p.gravity) * 1.0;
  EXPECT_LE(s.v_W[2], vMax + 1e-9);
  EXPECT_GT(s.v_W[2], 0.95 * vMax);
  EXPECT_NEAR(s.thrust, p.thrustMax, 1e-6);
  // The command is saturated at rateMax: the rate settles there (not at 100 rad/s), with a small transient overshoot
  // from the motor lag after the torque saturation ends.
  EXPECT_NEAR(s.w_B[2], p.rateMax[2], 0.02 * p.rateMax[2]);
  // Torque respects its limit.
  EXPECT_LE(std::fabs(s.torque_B[2]), p.torqueMax[2] + 1e-12);
}

TEST(QuadrotorSimulator, DragDissipatesKineticEnergy)
{
  vpQuadrotorSimulator sim;
  vpQuadrotorState s0 = vpQuadrotorState::atRest(0, 0, 1, 0);
  s0.v_W[0] = 5.0;
  s0.v_W[1] = -3.0;
  sim.setState(s0);
  double e = 34.0;
  for (int k = 0; k < 40; ++k) {
    sim.step(cmd(vpStandardGravity, 0, 0, 0), 0.05);
    const vpColVector v = sim.getState().v_W;
    const double ek = v[0] * v[0] + v[1] * v[1];
    EXPECT_LT(ek, e);
    e = ek;
  }
  // Linear drag 0.1 1/s: v(t) = v0 exp(-0.1 t).
  EXPECT_NEAR(sim.getState().v_W[0], 5.0 * std::exp(-0.1 * 2.0), 1e-3);
}

TEST(QuadrotorSimulator, RejectsBadInputAndKeepsState)
{
  vpQuadrotorSimulator sim;
  sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  sim.step(cmd(vpStandardGravity, 0.1, 0, 0), 0.05);
  const vpQuadrotorState before = sim.getState();
  EXPECT_THROW(sim.step(cmd(NAN, 0, 0, 0), 0.05), vpException);
  EXPECT_THROW(sim.step(cmd(vpStandardGravity, 0, INFINITY, 0), 0.05), vpException);
  EXPECT_THROW(sim.step(cmd(vpStandardGravity, 0, 0, 0), 0.0), vpException);
  EXPECT_THROW(sim.step(vpColVector(3, 0.0), 0.05), vpException);
  vpQuadrotorState bad = before;
  bad.q_WB = vpQuaternionVector(0, 0, 0, 0);
  EXPECT_THROW(sim.setState(bad), vpException);
  const vpQuadrotorState after = sim.getState();
  for (unsigned int i = 0; i < 3; ++i) {
    EXPECT_EQ(before.p_W[i], after.p_W[i]);
    EXPECT_EQ(before.w_B[i], after.w_B[i]);
  }
  vpQuadrotorParameters p;
  p.innerRate = 100.0;
  EXPECT_THROW(vpQuadrotorSimulator{p}, vpException);
}

TEST(QuadrotorScenario, DeterministicWithFixedSeed)
{
  auto fly = [](unsigned int seed) {
    vpQuadrotorScenarioOptions o = vpQuadrotorScenarioOptions::stationary();
    o.simulation.duration = 3;
    o.camera.pixelNoise = 1.5;
    o.camera.rangeNoise = 0.05;
    o.camera.dropout = 0.2;
    o.camera.dropoutBurst = 3;
    o.simulation.velocityNoise = 0.05;
    o.simulation.seed = seed;
    const vpQuadrotorScenario sc(o);
    vpQuadrotorIbvsController ibvs(sc.makeCamera().get_bMc(), sc.rStar(), sc.ibvsGains());
    return sc.run(ibvs);
  };
  const auto a = fly(11), b = fly(11), c = fly(12);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (size_t k = 0; k < a.size(); ++k) {
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(a[k].p[i], b[k].p[i]);
    EXPECT_EQ(a[k].measU, b[k].measU);
    EXPECT_EQ(a[k].measValid, b[k].measValid);
    differs = differs || a[k].measU != c[k].measU || a[k].p[0] != c[k].p[0];
  }
  EXPECT_TRUE(differs);
}

// The options refuse out-of-range and inconsistent values, naming the field.
TEST(QuadrotorScenario, OptionsAreValidatedNamingTheField)
{
  vpQuadrotorScenarioOptions o = vpQuadrotorScenarioOptions::gate();
  EXPECT_DOUBLE_EQ(o.simulation.rStar, 2.0);
  EXPECT_DOUBLE_EQ(o.camera.principalU(), 376.0); // image centre by default
  o.camera.imageWidth = 640;
  EXPECT_DOUBLE_EQ(o.camera.principalU(), 320.0);
  o.camera.boundWidth = 600;
  EXPECT_NO_THROW(o.validate());
  auto expectRefused = [](const vpQuadrotorScenarioOptions &bad, const std::string &field) {
    try {
      bad.validate();
      ADD_FAILURE() << "expected an exception naming " << field;
    } catch (const vpException &e) {
      EXPECT_NE(e.getStringMessage().find(field), std::string::npos) << e.getStringMessage();
    }
    EXPECT_THROW(vpQuadrotorScenario{bad}, vpException);
  };
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    vpQuadrotorScenarioOptions b = o;
    b.simulation.rStar = bad;
    expectRefused(b, "rStar");
  }
  vpQuadrotorScenarioOptions b = o;
  b.camera.boundWidth = 641; // wider than the image
  expectRefused(b, "boundWidth");
  b = o;
  b.camera.dropout = 1.0;
  expectRefused(b, "dropout");
  b = o;
  b.target.speed = 51;
  expectRefused(b, "speed");
  b = o;
  b.simulation.duration = 1e-3; // round(duration / dt) = 0 steps
  expectRefused(b, "duration");
  b = o;
  b.target.x = 2e6; // products of the simulation would overflow
  expectRefused(b, "target_x");
  EXPECT_THROW(vpQuadrotorScenarioOptions::preset("nowhere"), vpException);
  EXPECT_THROW(vpQuadrotorScenario("nowhere"), vpException);
}

// The indoor experiment: its room and camera, and the checks of the room.
TEST(QuadrotorScenario, ExperimentRoomIsValidated)
{
  const vpQuadrotorScenarioOptions o = vpQuadrotorScenarioOptions::experiment();
  ASSERT_TRUE(o.simulation.hasRoom());
  EXPECT_DOUBLE_EQ(*o.simulation.roomXMax - *o.simulation.roomXMin, 5.0);
  EXPECT_DOUBLE_EQ(*o.simulation.roomYMax - *o.simulation.roomYMin, 4.3);
  EXPECT_DOUBLE_EQ(*o.simulation.roomZMax - *o.simulation.roomZMin, 3.0);
  EXPECT_EQ(o.camera.imageWidth, 1280u);
  EXPECT_EQ(o.camera.imageHeight, 640u);
  EXPECT_NO_THROW(o.validate());
  vpQuadrotorScenarioOptions s3 = o;
  s3.simulation.roomXMax = -1; // max below min
  EXPECT_THROW(s3.validate(), vpException);
  vpQuadrotorScenarioOptions s4 = vpQuadrotorScenarioOptions::stationary(); // no room: one wall only is refused
  s4.simulation.roomZMin = 0;
  EXPECT_THROW(s4.validate(), vpException);
  s4.simulation.roomZMax = 3; // one axis only
  EXPECT_THROW(s4.validate(), vpException);
  s4.simulation.roomXMin = 0;
  s4.simulation.roomXMax = 5;
  s4.simulation.roomYMin = -2;
  s4.simulation.roomYMax = 2;
  EXPECT_NO_THROW(s4.validate());
}

// A heading of 90 deg moves the gate sideways (along y) with the same speed profile as along x.
TEST(SimulatedTarget, GateHeadingTurnsTheOscillation)
{
  const vpColVector p0{3.0, 0.5, 1.5};
  const vpSimulatedTarget along = vpSimulatedTarget::gate(p0, 1.5, 2.0, 1.0, 0.0);
  const vpSimulatedTarget side = vpSimulatedTarget::gate(p0, 1.5, 2.0, 1.0, M_PI / 2);
  for (double t : {0.3, 1.1, 2.7, 4.0}) {
    const vpColVector a = along.position(t), b = side.position(t), va = along.velocity(t), vb = side.velocity(t);
    EXPECT_NEAR(b[0], p0[0], 1e-12) << t;
    EXPECT_NEAR(b[1] - p0[1], a[0] - p0[0], 1e-12) << t;
    EXPECT_NEAR(b[2], a[2], 1e-12) << t;
    EXPECT_NEAR(vb[0], 0.0, 1e-12) << t;
    EXPECT_NEAR(vb[1], va[0], 1e-12) << t;
    // velocity() is the derivative of position() (central difference)
    const double h = 1e-5;
    EXPECT_NEAR(vb[1], (side.position(t + h)[1] - side.position(t - h)[1]) / (2 * h), 1e-6) << t;
  }
}

// A measurement source is delayed by latency_steps like the point camera: the controller sees at step k what the
// source returned at step k - L, and nothing before step L.
TEST(QuadrotorScenario, MeasurementSourceIsDelayedByTheLatency)
{
  vpQuadrotorScenarioOptions o = vpQuadrotorScenarioOptions::stationary();
  o.simulation.duration = 1;
  o.camera.latencySteps = 3;
  const vpQuadrotorScenario sc(o);
  const vpCameraSensorModel cam = sc.makeCamera();
  auto source = [&](const vpHomogeneousMatrix &wMb, const vpColVector &pT, double t) {
    vpCameraMeasurement m = cam.project(wMb, pT);
    m.u = 1000.0 * t; // a time stamp
    return m;
  };
  vpQuadrotorIbvsController ibvs(cam.get_bMc(), sc.rStar(), sc.ibvsGains());
  const std::vector<vpFlightRecord> log = sc.run(ibvs, source);
  ASSERT_EQ(log.size(), 20u);
  for (size_t k = 0; k < log.size(); ++k) {
    EXPECT_EQ(log[k].measValid, k >= 3) << k;
    if (k >= 3) {
      EXPECT_NEAR(log[k].measU, 1000.0 * log[k - 3].t, 1e-9) << k;
    }
  }
}

namespace {
// The truth vehicle held at a fixed attitude with the thrust that keeps its height: the horizontal acceleration it
// reaches (mean over the first 0.2 s from rest, where the drag is below 0.1 m/s^2) and the pixel where a target
// level with the camera, 2 m ahead, is seen.
struct HeldTilt
{
  double ax = 0, ay = 0, az = 0;
  vpCameraMeasurement seen;
};

HeldTilt holdTilt(const vpQuadrotorScenario &sc, double roll, double pitch)
{
  vpQuadrotorState x = vpQuadrotorState::atRest(0, 0, 1, 0.0);
  const vpRotationMatrix R(vpRxyzVector(roll, pitch, 0.0));
  x.q_WB = vpQuaternionVector(R);
  const double c = vpStandardGravity / (std::cos(roll) * std::cos(pitch));
  x.thrust = c;
  vpQuadrotorSimulator sim;
  sim.setState(x);
  HeldTilt h;
  const vpCameraSensorModel camera = sc.makeCamera();
  vpColVector p_T = x.p_W + static_cast<vpMatrix>(R) * camera.get_bMc().getTranslationVector();
  p_T[0] += 2.0;
  h.seen = camera.project(x.wMb(), p_T);
  for (int k = 0; k < 4; ++k)
    sim.step(cmd(c, 0, 0, 0), 0.05);
  const vpQuadrotorState y = sim.getState();
  h.ax = y.v_W[0] / 0.2;
  h.ay = y.v_W[1] / 0.2;
  h.az = y.v_W[2] / 0.2;
  return h;
}
} // namespace

// The physical limit of the operating envelope (doc/robustness.md, "Physical limit"). Along the line of sight the
// vehicle accelerates by pitching, which moves a level target vertically in the image: the largest acceleration
// that keeps it in the bound is g tan(beta_v), tan(beta_v) = (bound_h / 2) / f_y = 168 / 448.1, 3.68 m/s^2.
// Across it the vehicle rolls about the optical axis, which leaves a centred target where it is: the limit is the
// tilt limit's g tan(theta_max) = 9.81 m/s^2 (thrust g / cos(theta_max) = 13.9 <= thrust_max = 20 m/s^2).
TEST(OperatingEnvelope, PhysicalLimitsAlongAndAcrossTheLineOfSight)
{
  const vpQuadrotorScenario sc("gate");
  const vpCameraSensorModelOptions &o = sc.options().camera;
  const double vMin = o.principalV() - 0.5 * o.boundHeight;
  const double tanBeta = 0.5 * o.boundHeight / o.fy, aAlong = vpStandardGravity * tanBeta;
  EXPECT_NEAR(aAlong, 3.678, 1e-3);
  // Pitching forward (accelerating towards the target) by 2 % less / more than beta_v.
  const HeldTilt inside = holdTilt(sc, 0.0, 0.98 * std::atan(tanBeta));
  const HeldTilt outside = holdTilt(sc, 0.0, 1.02 * std::atan(tanBeta));
  std::printf("along: a = %.3f m/s^2 with the target at v = %.1f px, a = %.3f at v = %.1f px (bound from %.1f px), "
              "limit %.3f\n",
              inside.ax, inside.seen.v, outside.ax, outside.seen.v, vMin, aAlong);
  EXPECT_GT(inside.seen.v, vMin);
  EXPECT_LT(outside.seen.v, vMin);
  EXPECT_LT(inside.ax, aAlong);
  EXPECT_GT(outside.ax, aAlong - 0.1); // the drag of the first 0.2 s takes < 0.1 m/s^2
  EXPECT_NEAR(inside.ax, vpStandardGravity * std::tan(0.98 * std::atan(tanBeta)), 0.1);
  EXPECT_NEAR(inside.az, 0.0, 0.1);
  // Rolling at the tilt limit: the centred target stays centred, the lateral acceleration is g tan(theta_max).
  const double thetaMax = vpMath::rad(45.0); // vpServoNMPCConfig::tiltMax
  const HeldTilt roll = holdTilt(sc, thetaMax, 0.0);
  std::printf("across: a = %.3f m/s^2 at roll %.1f deg, target at (%.2f, %.2f) px\n", -roll.ay, vpMath::deg(thetaMax),
              roll.seen.u, roll.seen.v);
  EXPECT_NEAR(roll.seen.u, o.principalU(), 1e-6);
  EXPECT_NEAR(roll.seen.v, o.principalV(), 1e-6);
  EXPECT_NEAR(std::fabs(roll.ay), vpStandardGravity * std::tan(thetaMax), 0.15);
  EXPECT_LE(vpStandardGravity / std::cos(thetaMax), sc.options().simulation.thrustMax);
}
