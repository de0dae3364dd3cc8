/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
// Truth: the poses the images are rendered from. For each pose of a grid the rendered tag must be detected and its
// bearing and range must match the geometry of the pose (tag centre t = cMo translation): bearing t/|t|, range |t|.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpRotationMatrix.h>

#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagMeasurement.h>
#include <visp3/apriltag/vpAprilTagRenderer.h>
#include <visp3/apriltag/vpAprilTagTexture.h>

namespace {
const vpCameraParameters kCam(376.0, 376.0, 376.0, 240.0); // doc/simulator.md camera
constexpr unsigned int kW = 752, kH = 480;
constexpr double kTag = 0.16, kTarget = 0.30;

struct GridPose
{
  vpHomogeneousMatrix cMo;
  double tiltDeg;
  double rollDeg;
};

// Tag centre at depth Z seen at normalized image position (x, y); the tag is tilted about its own x then y axes and
// rolled about the optical axis.
vpHomogeneousMatrix makePose(double Z, double x, double y, double tiltXDeg, double tiltYDeg, double rollDeg)
{
  const vpRotationMatrix R = vpRotationMatrix(vpRxyzVector(0.0, 0.0, vpMath::rad(rollDeg))) *
                             vpRotationMatrix(vpRxyzVector(vpMath::rad(tiltXDeg), vpMath::rad(tiltYDeg), 0.0));
  return vpHomogeneousMatrix(vpTranslationVector(x * Z, y * Z, Z), R);
}

double angleDeg(const vpColVector &a, const vpColVector &b)
{
  const vpColVector c = vpColVector::crossProd(a, b);
  return vpMath::deg(std::atan2(c.frobeniusNorm(), vpColVector::dotProd(a, b)));
}
} // namespace

TEST(vpAprilTagTexture, MatchesLibraryLayout)
{
  const vpImage<unsigned char> T = vpAprilTagTexture::generate(vpDetectorAprilTag::TAG_36h11, 0, 0.16, 0.30, 10);
  // 0.16 m over 8 bits -> 0.02 m per bit, 10 texels per bit: 0.30 m target = 150 texels, tag 10 bits = 100 texels.
  EXPECT_EQ(T.getWidth(), 150u);
  EXPECT_EQ(T.getHeight(), 150u);
  EXPECT_EQ(T[0][0], 255);           // quiet zone
  EXPECT_EQ(T[25 + 5][25 + 5], 255); // the library's own one-bit white ring
  EXPECT_EQ(T[25 + 15][25 + 15], 0); // black border
  EXPECT_EQ(T[75][35], 0);           // black border, middle of the left side
  EXPECT_NEAR(vpAprilTagTexture::texelSize(vpDetectorAprilTag::TAG_36h11, 0.16, 10), 0.002, 1e-12);
  EXPECT_THROW(vpAprilTagTexture::generate(vpDetectorAprilTag::TAG_36h11, 0, 0.16, 0.10), vpException);
  EXPECT_THROW(vpAprilTagTexture::generate(vpDetectorAprilTag::TAG_36h11, 100000, 0.16, 0.30), vpException);
  EXPECT_THROW(vpAprilTagTexture::generate(vpDetectorAprilTag::TAG_36h11, 0, -1.0, 0.30), vpException);
  EXPECT_THROW(vpAprilTagTexture::familyFromString("42h0"), vpException);
  EXPECT_EQ(vpAprilTagTexture::familyFromString("tag36h11"), vpDetectorAprilTag::TAG_36h11);
}

// Tolerances, justified for this camera (1 px = 0.15 deg near the centre):
// - bearing: 0.15 deg, about 1 px. The centre is the intersection of the diagonals of four sub-pixel corners;
//   the residual is the renderer's bilinear texture sampling and the detector's edge fit (measured: at most
//   0.54 px / 0.082 deg, on the 24 px wide tag at 2.5 m tilted 30 deg; below 0.3 px for the facing tags).
// - range from pose: 4 % below 60 deg incidence, 5 % beyond (a fraction of a pixel of corner error over a 24 to
//   200 px wide tag; the oblique, far poses are the worst: measured at most 2.5 %).
// - range from apparent size (the paper's bounding-box estimate, vpFeatureBuilderSphereSO3): for a
//   fronto-parallel, unrolled tag 4 % (measured at most 1.7 %); it is biased by foreshortening and
//   by roll by construction, so the other poses only have to stay within 45 % (reported, not a precision claim).
// - detection: every pose whose viewing incidence (angle between the tag normal and the line of sight) is below
//   60 deg must be detected; more oblique poses are counted and reported.
TEST(vpAprilTagFeatureDetector, RecoversBearingAndRangeOverPoseGrid)
{
  vpAprilTagRenderer renderer(kCam, kW, kH);
  renderer.setTarget(vpDetectorAprilTag::TAG_36h11, 3, kTag, kTarget);
  vpAprilTagFeatureDetector detector(kCam, kTag);
  vpImage<unsigned char> I;

  int n = 0, detected = 0, oblique = 0;
  double maxBearing = 0.0, maxRangePose = 0.0, maxRangeSizeFacing = 0.0, maxRangeSizeAll = 0.0, maxPixel = 0.0;
  const std::vector<std::pair<double, double>> positions{{0.0, 0.0}, {-0.6, -0.35}, {0.5, 0.4}, {0.6, -0.3}};
  const std::vector<std::pair<double, double>> tilts{{0, 0}, {30, 0}, {0, -30}, {45, 20}};
  for (double Z : {0.6, 1.2, 2.5}) {
    for (const auto &xy : positions) {
      for (const auto &tilt : tilts) {
        for (double roll : {0.0, 30.0}) {
          const double x = xy.first, y = xy.second;
          const vpHomogeneousMatrix cMo = makePose(Z, x, y, tilt.first, tilt.second, roll);
          const vpTranslationVector t = cMo.getTranslationVector();
          const double r = t.frobeniusNorm();
          const vpColVector nTrue({t[0] / r, t[1] / r, t[2] / r});
          const vpColVector normal = cMo.getRotationMatrix().getCol(2);
          const double incidence = angleDeg(normal, nTrue);
          renderer.render(cMo, I);
          ++n;
          vpAprilTagDetection d;
          if (!detector.detect(I, 3, d)) {
            if (incidence < 60.0)
              ADD_FAILURE() << "not detected at Z=" << Z << " x=" << x << " y=" << y << " tilt=" << tilt.first << ","
                            << tilt.second << " roll=" << roll << " incidence=" << incidence;
            else
              ++oblique;
            continue;
          }
          ++detected;
          double u = 0.0, v = 0.0;
          vpMeterPixelConversion::convertPoint(kCam, t[0] / t[2], t[1] / t[2], u, v);
          const double eb = angleDeg(d.bearing, nTrue);
          const double ep = std::fabs(d.rangePose - r) / r;
          const double es = std::fabs(d.rangeSize - r) / r;
          if (std::getenv("GRID_VERBOSE"))
            std::printf("Z=%.1f x=%.2f y=%.2f tilt=%g,%g roll=%g inc=%.0f du=%.2f dv=%.2f eb=%.3f ep=%.4f es=%.3f\n", Z,
                        x, y, tilt.first, tilt.second, roll, incidence, d.centre.get_u() - u, d.centre.get_v() - v, eb,
                        ep, es);
          EXPECT_NEAR(d.bearing.frobeniusNorm(), 1.0, 1e-12);
          EXPECT_LT(eb, 0.15) << "Z=" << Z << " x=" << x << " y=" << y << " tilt=" << tilt.first;
          EXPECT_TRUE(d.poseValid);
          EXPECT_LT(ep, incidence < 60.0 ? 0.04 : 0.05)
              << "Z=" << Z << " x=" << x << " y=" << y << " tilt=" << tilt.first;
          if (roll == 0.0 && tilt.first == 0.0 && tilt.second == 0.0) {
            EXPECT_LT(es, 0.04) << "Z=" << Z << " x=" << x << " y=" << y;
            maxRangeSizeFacing = std::max(maxRangeSizeFacing, es);
          }
          EXPECT_LT(es, 0.45);
          maxPixel = std::max(maxPixel, std::hypot(d.centre.get_u() - u, d.centre.get_v() - v));
          maxBearing = std::max(maxBearing, eb);
          maxRangePose = std::max(maxRangePose, ep);
          maxRangeSizeAll = std::max(maxRangeSizeAll, es);

          vpFeatureSphereSO3 s;
          detector.buildFeature(d, s);
          EXPECT_LT(angleDeg(s.getBearing(), nTrue), 0.15);
          EXPECT_NEAR(s.getRange(), d.rangePose, 1e-12);
          detector.buildFeature(d, s, vpFeatureBuilderSphereSO3::RANGE_FROM_APPARENT_SIZE);
          EXPECT_NEAR(s.getRange(), d.rangeSize, 1e-12);
        }
      }
    }
  }
  std::printf("[grid] %d poses, %d detected, %d undetected beyond 60 deg incidence; max errors: pixel %.3f px, "
              "bearing %.4f deg, range(pose) %.2f %%, range(size) %.2f %% fronto-parallel, %.2f %% all\n",
              n, detected, oblique, maxPixel, maxBearing, 100 * maxRangePose, 100 * maxRangeSizeFacing,
              100 * maxRangeSizeAll);
  EXPECT_GE(detected, n - 6);
}

TEST(vpAprilTagFeatureDetector, NoTagMeansNoDetection)
{
  vpAprilTagRenderer renderer(kCam, kW, kH);
  vpAprilTagFeatureDetector detector(kCam, kTag);
  vpImage<unsigned char> I;
  // Target behind the camera: only grey / background.
  renderer.render(vpHomogeneousMatrix(0.0, 0.0, -1.0, 0.0, 0.0, 0.0), I);
  vpAprilTagDetection d;
  EXPECT_FALSE(detector.detect(I, -1, d));
  // Target far outside the field of view.
  renderer.render(vpHomogeneousMatrix(5.0, 0.0, 1.0, 0.0, 0.0, 0.0), I);
  EXPECT_FALSE(detector.detect(I, -1, d));
  EXPECT_TRUE(detector.getDetections().empty());
  // Wrong id requested: getDetections() still lists every tag of the image, the one rendered tag 0, centred on the
  // principal point (the target 1 m straight ahead) to the detector's sub-pixel accuracy.
  renderer.render(vpHomogeneousMatrix(0.0, 0.0, 1.0, 0.0, 0.0, 0.0), I);
  EXPECT_TRUE(detector.detect(I, 0, d));
  EXPECT_FALSE(detector.detect(I, 7, d));
  ASSERT_EQ(detector.getDetections().size(), 1u);
  const vpAprilTagDetection &only = detector.getDetections()[0];
  EXPECT_EQ(only.id, 0);
  EXPECT_LT(std::hypot(only.centre.get_u() - kCam.get_u0(), only.centre.get_v() - kCam.get_v0()), 0.5);
  EXPECT_NEAR(only.rangePose, 1.0, 0.01);
}

TEST(vpAprilTagRenderer, SeededNoiseAndBlurAreDeterministicAndStillDetected)
{
  vpAprilTagRenderer a(kCam, kW, kH), b(kCam, kW, kH);
  for (vpAprilTagRenderer *r : {&a, &b}) {
    r->setBlur(0.8);
    r->setNoise(4.0, 42);
  }
  const vpHomogeneousMatrix cMo = makePose(1.2, 0.1, -0.1, 20, 10, 5);
  vpImage<unsigned char> Ia, Ib, Ia2;
  a.render(cMo, Ia);
  b.render(cMo, Ib);
  EXPECT_TRUE(Ia == Ib);
  a.render(cMo, Ia2); // next noise draw differs
  EXPECT_FALSE(Ia == Ia2);
  vpAprilTagFeatureDetector detector(kCam, kTag);
  vpAprilTagDetection d;
  ASSERT_TRUE(detector.detect(Ia, 0, d));
  EXPECT_LT(std::fabs(d.rangePose - cMo.getTranslationVector().frobeniusNorm()), 0.03);
  EXPECT_THROW(a.setBlur(-1.0), vpException);
  EXPECT_THROW(a.setNoise(std::nan(""), 1), vpException);
}

TEST(vpAprilTagRenderer, MissingBackgroundFallsBackToGeneratedTexture)
{
  vpAprilTagRenderer r(kCam, kW, kH);
  r.setBackground("/nonexistent/background.png", 10.0, 1.0);
  EXPECT_TRUE(r.usesGeneratedBackground());
  vpImage<unsigned char> I;
  r.render(vpHomogeneousMatrix(0.0, 0.0, 1.0, 0.0, 0.0, 0.0), I);
  EXPECT_EQ(I.getWidth(), kW);
  vpAprilTagFeatureDetector detector(kCam, kTag);
  vpAprilTagDetection d;
  EXPECT_TRUE(detector.detect(I, 0, d));
  EXPECT_THROW(r.setBackground("", -1.0, 1.0), vpException);
  EXPECT_THROW(vpAprilTagRenderer(kCam, 0, 10), vpException);
}

// The runner's use: camera pose in W from a level front-looking camera (R_WC = R_BC, frames of doc/design.md), target
// from targetPose(). Truth: the poses.
TEST(vpAprilTagMeasurement, MeasuresScenarioTargetFromWorldPoses)
{
  vpAprilTagMeasurement meas(kCam, kW, kH);
  const vpRotationMatrix wRc{0, 0, 1, -1, 0, 0, 0, -1, 0}; // R_WC = R_BC of the level front camera
  const vpColVector p_T({20.0, 0.0, 1.0});
  const vpHomogeneousMatrix wMo = vpAprilTagMeasurement::targetPose(p_T);
  struct Case
  {
    double x, y, z, rollDeg, rangeTol;
  };
  // 20 m approach start (19 px tag): 5 %; closer: 2 %; a 40 deg roll of the camera about its optical axis.
  for (const Case &c : {Case{0.0, 0.0, 1.0, 0.0, 0.05}, Case{10.0, 1.0, 1.5, 0.0, 0.02},
                        Case{18.0, 0.0, 1.0, 0.0, 0.02}, Case{16.0, -0.5, 0.5, 40.0, 0.02}}) {
    const vpRotationMatrix roll(vpThetaUVector(vpMath::rad(c.rollDeg), 0.0, 0.0)); // about x_W, the optical axis
    const vpHomogeneousMatrix wMc(vpTranslationVector(c.x, c.y, c.z), roll * wRc);
    const vpAprilTagMeasurementResult &m = meas.measure(wMc, wMo);
    const double rTrue =
        std::sqrt((p_T[0] - c.x) * (p_T[0] - c.x) + (p_T[1] - c.y) * (p_T[1] - c.y) + (p_T[2] - c.z) * (p_T[2] - c.z));
    EXPECT_NEAR(m.trueRange, rTrue, 1e-9);
    ASSERT_TRUE(m.valid) << "x=" << c.x;
    EXPECT_EQ(m.id, 0);
    EXPECT_LT(std::fabs(m.range - rTrue) / rTrue, c.rangeTol) << "x=" << c.x;
    EXPECT_LT(std::hypot(m.u - m.trueU, m.v - m.trueV), 0.5) << "x=" << c.x;
    EXPECT_LT(angleDeg(m.bearing, m.trueBearing), 0.1);
    EXPECT_GT(m.detectMs, 0.0);
    vpFeatureSphereSO3 s;
    meas.buildFeature(s);
    EXPECT_NEAR(s.getRange(), m.range, 1e-12);
  }
  // A smaller tag (setTag) for close range: 1 m in front of it, the 0.5 m tag (95 px at fx 376) is measured.
  meas.setTag(0.5, 2);
  {
    const vpAprilTagMeasurementResult &m =
        meas.measure(vpHomogeneousMatrix(vpTranslationVector(19.0, 0.0, 1.0), wRc), wMo);
    ASSERT_TRUE(m.valid);
    EXPECT_EQ(m.id, 2);
    EXPECT_NEAR(m.range, 1.0, 0.02);
  }
  EXPECT_THROW(meas.setTag(-0.5), vpException);
  EXPECT_EQ(meas.getRenderer().getTagId(), 2); // unchanged by the failed call

  // Looking away from the target: an outage, and buildFeature refuses it.
  const vpHomogeneousMatrix wMcAway(vpTranslationVector(0.0, 0.0, 1.0),
                                    vpRotationMatrix(vpThetaUVector(0.0, 0.0, M_PI)) * wRc);
  const vpAprilTagMeasurementResult &m = meas.measure(wMcAway, wMo);
  EXPECT_FALSE(m.valid);
  EXPECT_FALSE(m.trueInFront);
  vpFeatureSphereSO3 s;
  EXPECT_THROW(meas.buildFeature(s), vpException);
}

// getLastResult() is the result measure() returned, getLastDetection() its detection (four corners around the
// centre); setRangeMethod() picks which of the detection's two ranges the result carries; setTagSize() scales both:
// a pinhole camera sees a tag of side k d at range k r exactly as the tag of side d at r, so a detector told the tag
// is twice its rendered size measures twice the range (relative 1e-6: the pose's iterative refinement).
TEST(vpAprilTagMeasurement, AccessorsRangeMethodAndTagSize)
{
  vpAprilTagMeasurement meas(kCam, kW, kH);
  const vpRotationMatrix wRc({0, 0, 1, -1, 0, 0, 0, -1, 0}); // camera looking along x_W
  const vpHomogeneousMatrix wMo = vpAprilTagMeasurement::targetPose(vpColVector({20.0, 0.0, 1.0}));
  const vpHomogeneousMatrix wMc(vpTranslationVector(12.0, 0.5, 1.2), wRc);
  const vpAprilTagMeasurementResult pose = meas.measure(wMc, wMo);
  ASSERT_TRUE(pose.valid);
  const vpAprilTagMeasurementResult &last = meas.getLastResult();
  EXPECT_EQ(last.range, pose.range);
  EXPECT_EQ(last.u, pose.u);
  EXPECT_EQ(pose.range, pose.rangePose); // the default method
  const vpAprilTagDetection &d = meas.getLastDetection();
  EXPECT_EQ(d.id, 0);
  EXPECT_EQ(d.rangePose, pose.rangePose);
  ASSERT_EQ(d.corners.size(), 4u);
  double cu = 0, cv = 0;
  for (const vpImagePoint &c : d.corners) {
    cu += 0.25 * c.get_u();
    cv += 0.25 * c.get_v();
  }
  EXPECT_LT(std::hypot(cu - pose.trueU, cv - pose.trueV), 0.5); // the square seen nearly face-on

  meas.setRangeMethod(vpFeatureBuilderSphereSO3::RANGE_FROM_APPARENT_SIZE);
  const vpAprilTagMeasurementResult size = meas.measure(wMc, wMo);
  ASSERT_TRUE(size.valid);
  EXPECT_EQ(size.range, size.rangeSize);
  EXPECT_EQ(size.rangePose, pose.rangePose); // same image, same detection

  meas.setTagSize(2.0 * meas.getRenderer().getTagSize());
  const vpAprilTagMeasurementResult twice = meas.measure(wMc, wMo);
  ASSERT_TRUE(twice.valid);
  EXPECT_NEAR(twice.rangeSize, 2.0 * size.rangeSize, 1e-12 * size.rangeSize);
  EXPECT_NEAR(twice.rangePose, 2.0 * pose.rangePose, 1e-6 * pose.rangePose);
}

// A tag cut by the image border can be decoded with the border as its edge, and its centre is then off by pixels
// (seen on the recorded gate sequence). With the default border margin such detections are dropped: every accepted
// detection must stay within the grid tolerance; without the margin some do not.
TEST(vpAprilTagFeatureDetector, DropsTagsCutByTheImageBorder)
{
  const vpCameraParameters cam(188.0, 188.0, 187.75, 119.75); // the recorded sequences' half-resolution camera
  vpAprilTagRenderer renderer(cam, 376, 240);
  renderer.setTarget(vpDetectorAprilTag::TAG_36h11, 0, 0.5, 0.75);
  vpAprilTagFeatureDetector withMargin(cam, 0.5), noMargin(cam, 0.5);
  EXPECT_EQ(withMargin.getBorderMargin(), 2.0); // the documented default
  noMargin.setBorderMargin(0.0);
  EXPECT_EQ(noMargin.getBorderMargin(), 0.0);
  EXPECT_THROW(noMargin.setBorderMargin(-1.0), vpException);
  vpImage<unsigned char> I;
  double worstWith = 0.0, worstWithout = 0.0;
  int accepted = 0;
  for (double vc = 150.0; vc <= 215.0; vc += 1.0) {
    const double Z = 0.94, y = (vc - cam.get_v0()) / cam.get_py();
    const vpHomogeneousMatrix cMo = makePose(Z, 0.0, y, -20.0, 0.0, 0.0);
    renderer.render(cMo, I);
    double u = 0.0, v = 0.0;
    vpMeterPixelConversion::convertPoint(cam, 0.0, y, u, v);
    vpAprilTagDetection d;
    if (withMargin.detect(I, 0, d)) {
      ++accepted;
      worstWith = std::max(worstWith, std::hypot(d.centre.get_u() - u, d.centre.get_v() - v));
    }
    if (noMargin.detect(I, 0, d))
      worstWithout = std::max(worstWithout, std::hypot(d.centre.get_u() - u, d.centre.get_v() - v));
  }
  std::printf("[border] accepted %d, worst centre error with margin %.2f px, without %.2f px\n", accepted, worstWith,
              worstWithout);
  EXPECT_GT(accepted, 10);
  EXPECT_LT(worstWith, 1.0);
  EXPECT_GT(worstWithout, 1.0);
}
