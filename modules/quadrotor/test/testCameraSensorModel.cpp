// Camera measurement model: projection geometry against ViSP's own projection and the frame conventions of
// the frames of doc/design.md, noise statistics, dropouts and latency; scenario start geometry.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/quadrotor/vpCameraSensorModel.h>
#include <visp3/quadrotor/vpQuadrotorScenario.h>

namespace {
vpCameraSensorModel makeCam(double tiltDeg = 0.0)
{
  return vpCameraSensorModel(vpCameraParameters(376, 380, 370, 250), 752, 480, vpColVector({0.1, 0.02, -0.03}),
                             tiltDeg);
}

vpHomogeneousMatrix pose(double x, double y, double z, double roll, double pitch, double yaw)
{
  const vpRotationMatrix R = vpRotationMatrix(vpThetaUVector(0, 0, yaw)) *
                             vpRotationMatrix(vpThetaUVector(0, pitch, 0)) *
                             vpRotationMatrix(vpThetaUVector(roll, 0, 0));
  return vpHomogeneousMatrix(vpTranslationVector(x, y, z), R);
}
} // namespace

TEST(CameraSensorModel, OpticalAxisProjectsToPrincipalPoint)
{
  for (double tilt : {0.0, 25.0, -10.0}) {
    vpCameraSensorModel cam = makeCam(tilt);
    const vpHomogeneousMatrix wMb = pose(1, 2, 3, 0.2, -0.3, 1.1);
    const vpHomogeneousMatrix wMc = wMb * cam.get_bMc();
    vpColVector p(3);
    for (unsigned int i = 0; i < 3; ++i)
      p[i] = wMc[i][3] + 5.0 * wMc[i][2]; // 5 m along the optical axis
    const vpCameraMeasurement m = cam.project(wMb, p);
    EXPECT_TRUE(m.inFront);
    EXPECT_TRUE(m.inImage);
    EXPECT_NEAR(m.u, 370.0, 1e-9);
    EXPECT_NEAR(m.v, 250.0, 1e-9);
    EXPECT_NEAR(m.range, 5.0, 1e-9);
    EXPECT_NEAR(m.bearing[2], 1.0, 1e-12);
  }
}

TEST(CameraSensorModel, FrameConventionsOfDesign)
{
  // The frames of doc/design.md. Level, yaw 0, no tilt: ahead -> centre, left (+y_B) -> u < u0, up (+z_B) -> v < v0.
  vpCameraSensorModel cam(vpCameraParameters(376, 376, 376, 240), 752, 480, vpColVector({0.1, 0, 0}), 0.0);
  const vpHomogeneousMatrix wMb = pose(0, 0, 1, 0, 0, 0);
  const vpCameraMeasurement ahead = cam.project(wMb, vpColVector({10.1, 0, 1}));
  EXPECT_NEAR(ahead.u, 376, 1e-9);
  EXPECT_NEAR(ahead.v, 240, 1e-9);
  EXPECT_NEAR(ahead.range, 10.0, 1e-9);
  EXPECT_LT(cam.project(wMb, vpColVector({10, 1, 1})).u, 376 - 10);
  EXPECT_LT(cam.project(wMb, vpColVector({10, 0, 2})).v, 240 - 10);
  // 45 deg to the left lands on the left image border (fx = 376 = half width: 90 deg HFOV).
  EXPECT_NEAR(cam.project(wMb, vpColVector({5.1, 5.0, 1})).u, 0.0, 1e-9);
  // Behind the camera: not in front, not valid.
  const vpCameraMeasurement behind = cam.project(wMb, vpColVector({-5, 0, 1}));
  EXPECT_FALSE(behind.inFront);
  EXPECT_FALSE(behind.valid);
  // Tilt 20 deg up: a point 20 deg above the body x axis is on the optical axis.
  vpCameraSensorModel tilted(vpCameraParameters(376, 376, 376, 240), 752, 480, vpColVector({0, 0, 0}), 20.0);
  const double a = vpMath::rad(20.0);
  const vpCameraMeasurement up = tilted.project(wMb, vpColVector({4 * std::cos(a), 0, 1 + 4 * std::sin(a)}));
  EXPECT_NEAR(up.u, 376, 1e-9);
  EXPECT_NEAR(up.v, 240, 1e-9);
}

TEST(CameraSensorModel, OffAxisMatchesViSPProjection)
{
  vpCameraSensorModel cam = makeCam(12.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int checked = 0;
  for (int n = 0; n < 200; ++n) {
    const vpHomogeneousMatrix wMb = pose(U(rng), U(rng), 1 + U(rng), 0.5 * U(rng), 0.5 * U(rng), 3 * U(rng));
    const vpColVector p = vpColVector({4 * U(rng), 4 * U(rng), 1 + 2 * U(rng)});
    const vpCameraMeasurement m = cam.project(wMb, p);
    vpPoint P(p[0], p[1], p[2]);
    const vpHomogeneousMatrix cMw = (wMb * cam.get_bMc()).inverse();
    P.track(cMw);
    EXPECT_EQ(m.inFront, P.get_Z() > 0);
    if (P.get_Z() <= 0.05)
      continue;
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(cam.getCameraParameters(), P.get_x(), P.get_y(), ip);
    EXPECT_NEAR(m.u, ip.get_u(), 1e-6);
    EXPECT_NEAR(m.v, ip.get_v(), 1e-6);
    EXPECT_NEAR(m.range, std::sqrt(P.get_X() * P.get_X() + P.get_Y() * P.get_Y() + P.get_Z() * P.get_Z()), 1e-9);
    const bool inside = ip.get_u() >= 0 && ip.get_u() <= 752 && ip.get_v() >= 0 && ip.get_v() <= 480;
    EXPECT_EQ(m.inImage, inside);
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(CameraSensorModel, NoiseHasConfiguredSpread)
{
  vpCameraSensorModel cam = makeCam();
  cam.setPixelNoise(2.0);
  cam.setRangeNoise(0.05);
  cam.setSeed(9);
  const vpHomogeneousMatrix wMb = pose(0, 0, 1, 0, 0, 0);
  const vpColVector p = vpColVector({6, 0.3, 1.2});
  const vpCameraMeasurement truth = cam.project(wMb, p);
  const int n = 5000;
  double su = 0, su2 = 0, sr2 = 0;
  for (int k = 0; k < n; ++k) {
    const vpCameraMeasurement m = cam.measure(wMb, p);
    ASSERT_TRUE(m.valid);
    su += m.u - truth.u;
    su2 += (m.u - truth.u) * (m.u - truth.u);
    sr2 += std::pow(m.range / truth.range - 1.0, 2);
    // The bearing follows the noisy pixel.
    EXPECT_NEAR(m.bearing[0] / m.bearing[2], (m.u - 370.0) / 376.0, 1e-9);
  }
  EXPECT_NEAR(su / n, 0.0, 0.1);
  EXPECT_NEAR(std::sqrt(su2 / n), 2.0, 0.1);
  EXPECT_NEAR(std::sqrt(sr2 / n), 0.05, 0.003);
}

TEST(CameraSensorModel, DropoutsFollowFractionAndBurst)
{
  const vpHomogeneousMatrix wMb = pose(0, 0, 1, 0, 0, 0);
  const vpColVector p = vpColVector({6, 0, 1});
  for (unsigned int burst : {1u, 5u}) {
    vpCameraSensorModel cam = makeCam();
    cam.setDropout(0.2, burst);
    cam.setSeed(4);
    const int n = 20000;
    int dropped = 0, run = 0;
    bool runsOk = true;
    for (int k = 0; k < n; ++k) {
      const vpCameraMeasurement m = cam.measure(wMb, p);
      EXPECT_EQ(m.valid, !m.dropped);
      if (m.dropped) {
        ++dropped;
        ++run;
      } else {
        if (run % burst != 0)
          runsOk = false; // every run of dropped samples is made of whole bursts
        run = 0;
      }
    }
    EXPECT_TRUE(runsOk) << "burst " << burst;
    EXPECT_NEAR(dropped / double(n), 0.2, 0.02) << "burst " << burst;
  }
}

TEST(CameraSensorModel, LatencyDelaysBySteps)
{
  vpCameraSensorModel cam = makeCam();
  EXPECT_EQ(cam.getLatency(), 0u);
  cam.setLatency(3);
  EXPECT_EQ(cam.getLatency(), 3u);
  cam.setSeed(1);
  vpCameraSensorModel ref = makeCam();
  for (int k = 0; k < 20; ++k) {
    const vpHomogeneousMatrix wMb = pose(0.1 * k, 0, 1, 0, 0, 0.02 * k);
    const vpColVector p = vpColVector({8, 0.5, 1});
    const vpCameraMeasurement m = cam.measure(wMb, p);
    if (k < 3) {
      EXPECT_FALSE(m.valid);
      continue;
    }
    EXPECT_TRUE(m.valid);
    EXPECT_EQ(m.stepIndex, k - 3);
    const vpHomogeneousMatrix wMbOld = pose(0.1 * (k - 3), 0, 1, 0, 0, 0.02 * (k - 3));
    const vpCameraMeasurement expected = ref.project(wMbOld, p);
    EXPECT_NEAR(m.u, expected.u, 1e-9);
    EXPECT_NEAR(m.range, expected.range, 1e-9);
  }
}

TEST(CameraSensorModel, RejectsBadConfiguration)
{
  EXPECT_THROW(vpCameraSensorModel(vpCameraParameters(376, 376, 376, 240), 0, 480, vpColVector({0, 0, 0}), 0),
               vpException);
  EXPECT_THROW(vpCameraSensorModel(vpCameraParameters(376, 376, 376, 240), 752, 480, vpColVector({0, 0, 0}), 95),
               vpException);
  vpCameraSensorModel cam = makeCam();
  EXPECT_THROW(cam.setPixelNoise(-1), vpException);
  EXPECT_THROW(cam.setDropout(1.0), vpException);
  EXPECT_THROW(cam.setDropout(0.1, 0), vpException);
  EXPECT_THROW(cam.measure(pose(0, 0, 1, 0, 0, 0), vpColVector({NAN, 0, 0})), vpException);
}

TEST(SimulatedTarget, VelocityIsTheDerivativeOfPosition)
{
  for (const char *name : {"stationary", "moving", "gate"}) {
    vpQuadrotorScenario sc(name);
    const vpSimulatedTarget target = sc.makeTarget();
    for (double t : {0.0, 0.3, 0.99, 1.5, 3.7, 12.2}) {
      const double h = 1e-5;
      const vpColVector fd =
          (target.position(t + h) - target.position(std::max(0.0, t - h))) / (t + h - std::max(0.0, t - h));
      const vpColVector v = target.velocity(t);
      for (unsigned int i = 0; i < 3; ++i)
        EXPECT_NEAR(v[i], fd[i], 1e-4) << name << " t=" << t;
    }
  }
  // S path: peak speed about 6 m/s after the ramp; gate: peak speed 2 m/s, amplitude 1.5 m.
  vpQuadrotorScenario moving("moving"), gate("gate");
  double vmax = 0, gmax = 0, amp = 0;
  for (double t = 1.0; t < 20.0; t += 0.01) {
    vmax = std::max(vmax, std::sqrt(moving.makeTarget().velocity(t).sumSquare()));
    gmax = std::max(gmax, std::sqrt(gate.makeTarget().velocity(t).sumSquare()));
    amp = std::max(amp, std::fabs(gate.makeTarget().position(t)[0] - 4.0));
  }
  EXPECT_NEAR(vmax, 5.93, 0.05);
  EXPECT_NEAR(gmax, 2.0, 0.01);
  EXPECT_NEAR(amp, 1.5, 0.01);
}

TEST(QuadrotorScenario, MovingStartsWithZeroImageAndRangeError)
{
  vpQuadrotorScenario sc("moving");
  const vpCameraSensorModel cam = sc.makeCamera();
  const vpCameraMeasurement m = cam.project(sc.startState().wMb(), sc.makeTarget().position(0.0));
  EXPECT_NEAR(m.u, sc.cameraParameters().get_u0(), 1e-9);
  EXPECT_NEAR(m.v, sc.cameraParameters().get_v0(), 1e-9);
  EXPECT_NEAR(m.range, sc.rStar(), 1e-9);
  EXPECT_EQ(sc.getName(), "moving");
}

// The principal point of the scenario camera: the image centre unless u0 / v0 are set (the documented default).
TEST(QuadrotorScenario, PrincipalPointDefaultsToTheImageCentre)
{
  vpCameraSensorModelOptions o;
  o.imageWidth = 640;
  o.imageHeight = 400;
  EXPECT_EQ(o.principalU(), 320.0);
  EXPECT_EQ(o.principalV(), 200.0);
  o.u0 = 300.5;
  o.v0 = 180.25;
  EXPECT_EQ(o.principalU(), 300.5);
  EXPECT_EQ(o.principalV(), 180.25);
  EXPECT_EQ(o.cameraParameters().get_v0(), 180.25);
}
