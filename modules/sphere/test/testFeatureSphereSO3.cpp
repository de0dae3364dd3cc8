// Tests of vpFeatureSphereSO3: interaction matrix against finite differences of the TRUE geometry (a camera moved
// by vpExponentialMap, a fixed 3D point re-projected), error convention, vpServo integration with a simulated
// camera, selection masks and input validation.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureException.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include <visp3/sphere/vpFeatureSphereSO3.h>

namespace {
std::mt19937 &rng()
{
  static std::mt19937 g(4242);
  return g;
}

double U(double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(rng());
}

vpColVector randomTwist(double vmax, double wmax)
{
  vpColVector v(6);
  for (unsigned int i = 0; i < 3; ++i) {
    v[i] = U(-vmax, vmax);
    v[i + 3] = U(-wmax, wmax);
  }
  return v;
}

// Feature of the world point oP seen by the camera cMo moved by twist v (camera frame) during t.
vpFeatureSphereSO3 featureAfter(const vpHomogeneousMatrix &cMo, const vpColVector &v, double t, const vpPoint &oP)
{
  const vpHomogeneousMatrix cMo_t = vpExponentialMap::direct(v, t).inverse() * cMo;
  vpPoint P = oP;
  P.changeFrame(cMo_t);
  vpFeatureSphereSO3 s;
  s.buildFrom(P);
  return s;
}

double angleBetween(const vpColVector &a, const vpColVector &b)
{
  return std::atan2(vpColVector::crossProd(a, b).frobeniusNorm(), vpColVector::dotProd(a, b));
}

void expectSameState(const vpFeatureSphereSO3 &a, const vpFeatureSphereSO3 &b)
{
  const vpColVector na = a.getBearing(), nb = b.getBearing();
  for (unsigned int i = 0; i < 3; ++i) {
    EXPECT_EQ(na[i], nb[i]);
  }
  EXPECT_EQ(a.getRange(), b.getRange());
  const vpColVector sa = a.get_s(), sb = b.get_s();
  for (unsigned int i = 0; i < 3; ++i) {
    EXPECT_EQ(sa[i], sb[i]);
  }
}
} // namespace

// Tangent rate: a(t) = q(t) [-] q(0) with q(t) from the re-projected point; compare d a/dt and d r/dt with L v.
TEST(vpFeatureSphereSO3, InteractionMatchesTrueGeometry)
{
  const double h = 1e-5;
  for (int k = 0; k < 300; ++k) {
    // Point anywhere around the camera (also behind it: a spherical feature is valid there).
    const vpPoint oP(U(-1, 1), U(-1, 1), U(-1, 1));
    const vpHomogeneousMatrix cMo(U(-0.5, 0.5), U(-0.5, 0.5), U(0.5, 3.0), U(-1, 1), U(-1, 1), U(-3, 3));
    vpPoint P = oP;
    P.changeFrame(cMo);
    if (std::sqrt(P.get_X() * P.get_X() + P.get_Y() * P.get_Y() + P.get_Z() * P.get_Z()) < 0.2) {
      continue;
    }
    vpFeatureSphereSO3 s0;
    s0.buildFrom(P);
    const vpColVector v = randomTwist(1.0, 1.0);
    const vpFeatureSphereSO3 sp = featureAfter(cMo, v, h, oP);
    const vpFeatureSphereSO3 sm = featureAfter(cMo, v, -h, oP);
    const vpColVector ap = sp.getSphereElement().boxminus(s0.getSphereElement());
    const vpColVector am = sm.getSphereElement().boxminus(s0.getSphereElement());
    const vpColVector Lv = s0.interaction() * v;
    EXPECT_NEAR(Lv[0], (ap[0] - am[0]) / (2 * h), 1e-5);
    EXPECT_NEAR(Lv[1], (ap[1] - am[1]) / (2 * h), 1e-5);
    EXPECT_NEAR(Lv[2], (sp.getRange() - sm.getRange()) / (2 * h), 1e-5);
  }
}

// With s* = s(0) the error e(t) = -(s* [-] s(t)), r(t) - r* must satisfy de/dt = L v at t = 0 (it is what vpServo
// relies on). Near s* it holds to first order in the distance to s*.
TEST(vpFeatureSphereSO3, ErrorRateMatchesInteractionAtDesired)
{
  const double h = 1e-5;
  for (int k = 0; k < 200; ++k) {
    const vpPoint oP(U(-0.3, 0.3), U(-0.3, 0.3), 0.0);
    const vpHomogeneousMatrix cMo(U(-0.2, 0.2), U(-0.2, 0.2), U(0.5, 2.0), U(-0.5, 0.5), U(-0.5, 0.5), U(-3, 3));
    vpPoint P = oP;
    P.changeFrame(cMo);
    vpFeatureSphereSO3 s0;
    s0.buildFrom(P);
    const vpFeatureSphereSO3 s_star = s0;
    const vpColVector v = randomTwist(0.5, 0.5);
    vpFeatureSphereSO3 sp = featureAfter(cMo, v, h, oP);
    vpFeatureSphereSO3 sm = featureAfter(cMo, v, -h, oP);
    const vpColVector de = (sp.error(s_star) - sm.error(s_star)) / (2 * h);
    const vpColVector Lv = s0.interaction() * v;
    for (unsigned int i = 0; i < 3; ++i) {
      EXPECT_NEAR(de[i], Lv[i], 1e-5);
    }
  }
}

TEST(vpFeatureSphereSO3, ErrorIsMinusBoxminusInCurrentPlane)
{
  vpFeatureSphereSO3 s, s_star;
  s.buildFrom(vpColVector({0.3, -0.2, 1.0}), 1.7);
  s_star.buildFrom(vpColVector({-0.5, 0.1, 0.8}), 0.6);
  const vpColVector e = s.error(s_star);
  ASSERT_EQ(e.size(), 3u);
  // Moving from s along -e (the servo direction) reaches s*: the tangent part points from s* to s.
  vpColVector a(2);
  a[0] = -e[0];
  a[1] = -e[1];
  const vpColVector reached = s.getSphereElement().boxplus(a).bearing();
  const vpColVector target = s_star.getBearing();
  for (unsigned int i = 0; i < 3; ++i) {
    EXPECT_NEAR(reached[i], target[i], 1e-12);
  }
  EXPECT_NEAR(std::hypot(e[0], e[1]), angleBetween(s.getBearing(), s_star.getBearing()), 1e-12);
  EXPECT_NEAR(e[2], 1.7 - 0.6, 1e-15);
}

TEST(vpFeatureSphereSO3, SelectionPicksRows)
{
  vpFeatureSphereSO3 s, s_star;
  s.buildFrom(0.2, -0.1, 1.5);
  s_star.buildFrom(0.0, 0.0, 0.5);
  const vpMatrix L = s.interaction();
  const vpColVector e = s.error(s_star);
  EXPECT_EQ(s.getDimension(), 3u);
  EXPECT_EQ(s.getDimension(vpFeatureSphereSO3::selectTangent()), 2u);
  const unsigned int masks[] = {vpFeatureSphereSO3::selectTangent1(), vpFeatureSphereSO3::selectTangent2(),
                                vpFeatureSphereSO3::selectRange()};
  for (unsigned int k = 0; k < 3; ++k) {
    const vpMatrix Lk = s.interaction(masks[k]);
    const vpColVector ek = s.error(s_star, masks[k]);
    ASSERT_EQ(Lk.getRows(), 1u);
    ASSERT_EQ(ek.size(), 1u);
    EXPECT_EQ(ek[0], e[k]);
    for (unsigned int j = 0; j < 6; ++j) {
      EXPECT_EQ(Lk[0][j], L[k][j]);
    }
  }
  const vpMatrix Lr = s.interaction(vpFeatureSphereSO3::selectTangent2() | vpFeatureSphereSO3::selectRange());
  ASSERT_EQ(Lr.getRows(), 2u);
  EXPECT_EQ(Lr[0][3], L[1][3]);
  EXPECT_EQ(Lr[1][0], L[2][0]);
}

TEST(vpFeatureSphereSO3, DefaultAndDuplicateAreIdentity)
{
  vpFeatureSphereSO3 s;
  s.buildFrom(vpColVector({1.0, 2.0, -3.0}), 4.0);
  std::unique_ptr<vpFeatureSphereSO3> d(s.duplicate());
  const vpColVector n = d->getBearing();
  EXPECT_EQ(n[0], 0.0);
  EXPECT_EQ(n[1], 0.0);
  EXPECT_EQ(n[2], 1.0);
  EXPECT_EQ(d->getRange(), 1.0);
  const vpColVector sd = d->get_s();
  EXPECT_EQ(sd[0], 0.0);
  EXPECT_EQ(sd[1], 0.0);
  EXPECT_EQ(sd[2], 1.0);
  s.init();
  EXPECT_EQ(s.getBearing()[2], 1.0);
}

TEST(vpFeatureSphereSO3, BadInputThrowsAndLeavesStateUnchanged)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  vpFeatureSphereSO3 s;
  s.buildFrom(vpColVector({0.1, 0.2, 1.0}), 2.0);
  const vpFeatureSphereSO3 ref = s;
  EXPECT_THROW(s.buildFrom(vpColVector({0.1, 0.2, 1.0}), 0.0), vpFeatureException);
  EXPECT_THROW(s.buildFrom(vpColVector({0.1, 0.2, 1.0}), -1.0), vpFeatureException);
  EXPECT_THROW(s.buildFrom(vpColVector({0.1, 0.2, 1.0}), nan), vpFeatureException);
  EXPECT_THROW(s.buildFrom(vpColVector({0.1, 0.2, 1.0}), inf), vpFeatureException);
  EXPECT_THROW(s.buildFrom(vpColVector({0.0, 0.0, 0.0}), 1.0), vpFeatureException);
  EXPECT_THROW(s.buildFrom(vpColVector({nan, 0.0, 1.0}), 1.0), vpFeatureException);
  EXPECT_THROW(s.buildFrom(vpColVector({1.0, 0.0}), 1.0), vpFeatureException);
  EXPECT_THROW(s.buildFrom(0.1, 0.1, 0.0), vpFeatureException);
  EXPECT_THROW(s.buildFrom(0.1, 0.1, -2.0), vpFeatureException);
  EXPECT_THROW(s.buildFrom(nan, 0.1, 1.0), vpFeatureException);
  vpPoint P(0.0, 0.0, 0.0);
  P.changeFrame(vpHomogeneousMatrix()); // camera-frame point at the optical centre
  EXPECT_THROW(s.buildFrom(P), vpFeatureException);
  const vpCameraParameters cam(600, 600, 320, 240);
  EXPECT_THROW(s.buildFrom(vpImagePoint(nan, 10.0), cam, 1.0), vpFeatureException);
  EXPECT_THROW(s.buildFrom(vpImagePoint(10.0, 10.0), cam, -1.0), vpFeatureException);
  expectSameState(s, ref);
  vpFeaturePoint p;
  EXPECT_THROW(s.error(p), vpFeatureException);
  expectSameState(s, ref);
}

TEST(vpFeatureSphereSO3, PointBehindCameraIsValidAndDisplayIsSafe)
{
  vpFeatureSphereSO3 s;
  s.buildFrom(vpColVector({0.0, 0.5, -1.0}), 1.0);
  EXPECT_LT(s.getBearing()[2], 0.0);
  const vpMatrix L = s.interaction();
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      EXPECT_TRUE(std::isfinite(L[i][j]));
  vpImage<unsigned char> I(480, 640, 0);
  const vpCameraParameters cam(600, 600, 320, 240);
  s.display(cam, I); // no display attached and n_z < 0: must not draw nor throw
  s.buildFrom(0.1, 0.1, 1.0);
  vpImage<vpRGBa> Ic(480, 640);
  s.display(cam, Ic);
  SUCCEED();
}

// Classical IBVS with a simulated 6-DOF camera: one point, 3 rows (tangent + range), from 120 degrees of bearing
// error. The task error must equal the feature error at every iteration, and the servo must converge.
TEST(vpFeatureSphereSO3, ServoConvergesFrom120Degrees)
{
  const vpPoint oP(0.0, 0.0, 0.0);
  // Camera placed so that the point is at 120 deg from the optical axis, at 1 m.
  const double ang = vpMath::rad(120.0);
  vpHomogeneousMatrix cMo(std::sin(ang), 0.0, std::cos(ang), 0.0, 0.0, 0.0);
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  robot.setPosition(cMo.inverse()); // wMc with w = o
  vpFeatureSphereSO3 s, s_star;
  s_star.buildFrom(vpColVector({0.0, 0.0, 1.0}), 0.5);
  vpPoint P = oP;
  P.track(cMo);
  s.buildFrom(P);
  EXPECT_NEAR(vpMath::deg(angleBetween(s.getBearing(), s_star.getBearing())), 120.0, 1e-9);
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  task.setLambda(1.0);
  robot.setMaxTranslationVelocity(10.0);
  task.addFeature(s, s_star);
  double err = 0.0;
  int it = 0;
  for (; it < 1000; ++it) {
    cMo = robot.getPosition().inverse();
    P.track(cMo);
    s.buildFrom(P);
    const vpColVector v = task.computeControlLaw();
    const vpColVector eTask = task.getError();
    const vpColVector eFeat = s.error(s_star);
    ASSERT_EQ(eTask.size(), 3u);
    for (unsigned int i = 0; i < 3; ++i) {
      ASSERT_NEAR(eTask[i], eFeat[i], 1e-15);
    }
    err = eFeat.frobeniusNorm();
    if (err < 1e-6) {
      break;
    }
    robot.setVelocity(vpRobot::CAMERA_FRAME, v);
  }
  EXPECT_LT(err, 1e-6) << "after " << it << " iterations";
  EXPECT_NEAR(angleBetween(s.getBearing(), s_star.getBearing()), 0.0, 1e-6);
  EXPECT_NEAR(s.getRange(), 0.5, 1e-6);
  task.kill();
}

// vpServo::addFeature(s) without s*: s* is the duplicate's identity (bearing on the optical axis, range 1).
TEST(vpFeatureSphereSO3, ServoWithImplicitIdentityDesired)
{
  vpFeatureSphereSO3 s;
  s.buildFrom(vpColVector({0.4, -0.3, 1.0}), 2.0);
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  task.setLambda(0.5);
  task.addFeature(s);
  task.computeControlLaw();
  const vpColVector e = task.getError();
  vpFeatureSphereSO3 identity;
  const vpColVector expected = s.error(identity);
  ASSERT_EQ(e.size(), 3u);
  for (unsigned int i = 0; i < 3; ++i) {
    EXPECT_EQ(e[i], expected[i]);
  }
  EXPECT_NEAR(e[2], 1.0, 1e-15);
  task.kill();
}

TEST(vpFeatureSphereSO3, CopyIsDeepAndSelfAssignmentIsSafe)
{
  vpFeatureSphereSO3 a;
  a.buildFrom(vpColVector({0.2, 0.1, 1.0}), 1.3);
  vpFeatureSphereSO3 b(a);
  b.buildFrom(vpColVector({-0.2, 0.0, 1.0}), 0.7);
  EXPECT_EQ(a.getRange(), 1.3);
  EXPECT_EQ(b.getRange(), 0.7);
  vpFeatureSphereSO3 &ra = a;
  a = ra; // self-assignment
  EXPECT_EQ(a.getRange(), 1.3);
  b = a;
  expectSameState(a, b);
  const vpMatrix La = a.interaction(), Lb = b.interaction();
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      EXPECT_EQ(La[i][j], Lb[i][j]);
}
