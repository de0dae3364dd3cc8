// Tests of vpFeatureBuilderSphereSO3: the apparent-size range against projected geometry, and the AprilTag builder
// on a tag rendered by the apriltag library + vpImageSimulator and detected by vpDetectorAprilTag.
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpImageSimulator.h>
#include <visp3/visual_features/vpFeatureException.h>

#include <visp3/sphere/vpFeatureBuilderSphereSO3.h>

namespace {
const vpCameraParameters kCam(600.0, 590.0, 320.0, 240.0);

std::vector<vpImagePoint> projectSquare(const vpHomogeneousMatrix &cMo, double d, vpImagePoint &centre)
{
  std::vector<vpImagePoint> px;
  const double h = d / 2.0;
  for (const vpPoint &X : {vpPoint(-h, -h, 0), vpPoint(h, -h, 0), vpPoint(h, h, 0), vpPoint(-h, h, 0)}) {
    vpPoint P = X;
    P.track(cMo);
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(kCam, P.get_x(), P.get_y(), ip);
    px.push_back(ip);
  }
  vpPoint O(0, 0, 0);
  O.track(cMo);
  vpMeterPixelConversion::convertPoint(kCam, O.get_x(), O.get_y(), centre);
  return px;
}

double norm3(const vpTranslationVector &t)
{
  return std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
}

double angleBetween(const vpColVector &a, const vpColVector &b)
{
  return std::atan2(vpColVector::crossProd(a, b).frobeniusNorm(), vpColVector::dotProd(a, b));
}

// Renders tag 36h11 #id whose black square has side d (m) at pose cMo into a 640x480 grey image.
vpImage<unsigned char> renderTag(int id, double d, const vpHomogeneousMatrix &cMo)
{
  apriltag_family_t *tf = tag36h11_create();
  image_u8_t *img = apriltag_to_image(tf, id);
  const int cells = tf->total_width;               // 10 cells including the white border
  const double cellSize = d / tf->width_at_border; // the black square spans width_at_border cells
  const unsigned int scale = 30;                   // texture pixels per cell
  vpImage<unsigned char> tex(static_cast<unsigned int>(img->height) * scale,
                             static_cast<unsigned int>(img->width) * scale);
  for (unsigned int i = 0; i < tex.getHeight(); ++i)
    for (unsigned int j = 0; j < tex.getWidth(); ++j)
      tex[i][j] = img->buf[(i / scale) * static_cast<unsigned int>(img->stride) + j / scale];
  image_u8_destroy(img);
  tag36h11_destroy(tf);

  const double H = cells * cellSize / 2.0;
  vpColVector X[4];
  const double corners[4][2] = {{-H, -H}, {H, -H}, {H, H}, {-H, H}}; // top-left, top-right, bottom-right, bottom-left
  for (int k = 0; k < 4; ++k) {
    X[k].resize(3);
    X[k][0] = corners[k][0];
    X[k][1] = corners[k][1];
    X[k][2] = 0.0;
  }
  vpImageSimulator sim;
  sim.setInterpolationType(vpImageSimulator::SIMPLE);
  sim.init(tex, X);
  sim.setCleanPreviousImage(true, vpColor(200, 200, 200));
  sim.setCameraPosition(cMo);
  vpImage<unsigned char> I(480, 640, 200);
  sim.getImage(I, kCam);
  return I;
}
} // namespace

// A fronto-parallel square anywhere in the image: d / max(w/px, h/py) is its depth and |(x, y, 1)| makes it the
// range, exactly (the projection of a fronto-parallel square is an axis-aligned square scaled by f/Z).
TEST(vpFeatureBuilderSphereSO3, ApparentSizeIsExactForFrontoParallelTarget)
{
  std::mt19937 g(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double Z = 0.5 + 4.0 * std::abs(U(g));
    const vpHomogeneousMatrix cMo(0.4 * Z * U(g), 0.3 * Z * U(g), Z, 0.0, 0.0, 0.0);
    vpImagePoint centre;
    const std::vector<vpImagePoint> px = projectSquare(cMo, 0.16, centre);
    const double r = vpFeatureBuilderSphereSO3::rangeFromApparentSize(kCam, centre, px, 0.16);
    EXPECT_NEAR(r, norm3(cMo.getTranslationVector()), 1e-9 * Z);
    vpFeatureSphereSO3 s;
    vpFeatureBuilderSphereSO3::create(s, kCam, centre, px, 0.16);
    EXPECT_NEAR(s.getRange(), r, 1e-12);
    vpColVector t(3);
    for (unsigned int i = 0; i < 3; ++i)
      t[i] = cMo[i][3];
    EXPECT_NEAR(angleBetween(s.getBearing(), t), 0.0, 1e-9);
  }
}

// The documented limitation: a square turned by 45 deg about the optical axis has a sqrt(2) larger bounding box.
TEST(vpFeatureBuilderSphereSO3, ApparentSizeUnderestimatesRotatedTarget)
{
  const vpHomogeneousMatrix cMo(0.0, 0.0, 2.0, 0.0, 0.0, vpMath::rad(45.0));
  vpImagePoint centre;
  const std::vector<vpImagePoint> px = projectSquare(cMo, 0.2, centre);
  // Use equal focal lengths for the exact ratio.
  const vpCameraParameters cam(600.0, 600.0, 320.0, 240.0);
  std::vector<vpImagePoint> px2;
  for (const vpImagePoint &p : px)
    px2.push_back(vpImagePoint(240.0 + (p.get_v() - 240.0) * 600.0 / 590.0, p.get_u()));
  const double r = vpFeatureBuilderSphereSO3::rangeFromApparentSize(cam, vpImagePoint(240, 320), px2, 0.2);
  EXPECT_NEAR(r, 2.0 / std::sqrt(2.0), 1e-9);
}

TEST(vpFeatureBuilderSphereSO3, BadInputThrowsAndLeavesFeatureUnchanged)
{
  vpFeatureSphereSO3 s;
  s.buildFrom(vpColVector({0.1, 0.0, 1.0}), 3.0);
  const std::vector<vpImagePoint> ok = {vpImagePoint(100, 100), vpImagePoint(100, 200), vpImagePoint(200, 200)};
  const vpImagePoint c(150, 150);
  EXPECT_THROW(vpFeatureBuilderSphereSO3::create(s, kCam, c, ok, 0.0), vpFeatureException);
  EXPECT_THROW(vpFeatureBuilderSphereSO3::create(s, kCam, c, ok, -1.0), vpFeatureException);
  EXPECT_THROW(vpFeatureBuilderSphereSO3::create(s, kCam, c, {vpImagePoint(1, 1)}, 0.1), vpFeatureException);
  EXPECT_THROW(vpFeatureBuilderSphereSO3::create(s, kCam, c, {vpImagePoint(1, 1), vpImagePoint(1, 1)}, 0.1),
               vpFeatureException);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(vpFeatureBuilderSphereSO3::create(s, kCam, c, {vpImagePoint(nan, 1), vpImagePoint(5, 5)}, 0.1),
               vpFeatureException);
  EXPECT_THROW(vpFeatureBuilderSphereSO3::create(s, kCam, vpImagePoint(100, 100), -1.0), vpFeatureException);
  vpDetectorAprilTag detector;
  EXPECT_THROW(vpFeatureBuilderSphereSO3::create(s, kCam, detector, 0, 0.1), vpFeatureException);
  EXPECT_NEAR(s.getRange(), 3.0, 0.0);
  EXPECT_NEAR(s.getBearing()[0], 0.1 / std::sqrt(1.01), 1e-15);
}

TEST(vpFeatureBuilderSphereSO3, FromPointAndImagePoint)
{
  vpPoint P(0.05, -0.02, 0.0);
  P.track(vpHomogeneousMatrix(0.1, 0.2, 1.5, 0.1, -0.2, 0.3));
  vpFeatureSphereSO3 s;
  vpFeatureBuilderSphereSO3::create(s, P);
  const double r = std::sqrt(P.get_X() * P.get_X() + P.get_Y() * P.get_Y() + P.get_Z() * P.get_Z());
  EXPECT_NEAR(s.getRange(), r, 1e-15);
  EXPECT_NEAR(s.getBearing()[2], P.get_Z() / r, 1e-15);
  vpImagePoint ip;
  vpMeterPixelConversion::convertPoint(kCam, P.get_x(), P.get_y(), ip);
  vpFeatureSphereSO3 s2;
  vpFeatureBuilderSphereSO3::create(s2, kCam, ip, r);
  EXPECT_NEAR(angleBetween(s.getBearing(), s2.getBearing()), 0.0, 1e-12);
}

// End to end: a rendered tag, ViSP's detector, both range methods against the true pose.
TEST(vpFeatureBuilderSphereSO3, RenderedAprilTagGivesBearingAndRange)
{
  const double d = 0.12;
  const vpHomogeneousMatrix cMo(0.06, -0.04, 0.8, vpMath::rad(10.0), vpMath::rad(-5.0), 0.0);
  const vpImage<unsigned char> I = renderTag(3, d, cMo);
  vpDetectorAprilTag detector(vpDetectorAprilTag::TAG_36h11);
  ASSERT_TRUE(detector.detect(I));
  ASSERT_EQ(detector.getNbObjects(), 1u);
  EXPECT_EQ(detector.getTagsId()[0], 3);
  vpColVector t(3);
  for (unsigned int i = 0; i < 3; ++i)
    t[i] = cMo[i][3];
  const double r_true = t.frobeniusNorm();

  vpFeatureSphereSO3 s_pose, s_size;
  vpFeatureBuilderSphereSO3::create(s_pose, kCam, detector, 0, d, vpFeatureBuilderSphereSO3::RANGE_FROM_POSE);
  vpFeatureBuilderSphereSO3::create(s_size, kCam, detector, 0, d, vpFeatureBuilderSphereSO3::RANGE_FROM_APPARENT_SIZE);
  std::cout << "rendered tag: true range " << r_true << " m, from pose " << s_pose.getRange()
            << " m, from apparent size " << s_size.getRange() << " m, centre error "
            << angleBetween(s_pose.getBearing(), t) << " rad" << std::endl;
  // Centre within about a pixel (1/600 rad) of the true tag centre.
  EXPECT_LT(angleBetween(s_pose.getBearing(), t), 2.0 / 600.0);
  EXPECT_NEAR(s_pose.getRange(), r_true, 0.01 * r_true);
  // The bounding-box estimate is coarser (tilt, pixel quantisation): a few percent.
  EXPECT_NEAR(s_size.getRange(), r_true, 0.04 * r_true);
}
