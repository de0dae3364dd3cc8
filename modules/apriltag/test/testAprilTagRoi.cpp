/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
// Region-of-interest detection (vpAprilTagDetectorOptions::useRoi). Truth: the poses the images are rendered from.
// The tag centre projects at the image of the cMo translation, its black-border corners at the images of
// (+-d/2, +-d/2, 0) in the target frame: the ROI result must match them in full-image pixels, as the full-frame
// detection does, and must agree with the full-frame detection itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpRotationMatrix.h>

#include <visp3/apriltag/vpAprilTagDetectorOptions.h>
#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagMeasurement.h>
#include <visp3/apriltag/vpAprilTagRenderer.h>

namespace {
const vpCameraParameters kCam(376.0, 376.0, 376.0, 240.0); // 752 x 480, 90 deg horizontal field of view
constexpr unsigned int kW = 752, kH = 480;
constexpr double kTag = 0.5, kTarget = 0.75;

vpImagePoint project(const vpHomogeneousMatrix &cMo, double X, double Y)
{
  vpColVector p = cMo * vpColVector({X, Y, 0.0, 1.0});
  double u = 0.0, v = 0.0;
  vpMeterPixelConversion::convertPoint(kCam, p[0] / p[2], p[1] / p[2], u, v);
  return vpImagePoint(v, u);
}

// Largest distance from a detected corner to the nearest true corner (px).
double cornerError(const vpAprilTagDetection &d, const vpHomogeneousMatrix &cMo)
{
  const double h = 0.5 * kTag;
  const std::vector<vpImagePoint> truth = {project(cMo, -h, -h), project(cMo, h, -h), project(cMo, h, h),
                                           project(cMo, -h, h)};
  double worst = 0.0;
  for (const vpImagePoint &c : d.corners) {
    double best = std::numeric_limits<double>::infinity();
    for (const vpImagePoint &t : truth)
      best = std::min(best, vpImagePoint::distance(c, t));
    worst = std::max(worst, best);
  }
  return worst;
}

// A smooth approach: the tag drifts across the image while the camera closes from 6 m to 2.5 m, tilted and rolled.
vpHomogeneousMatrix approachPose(int k, int n)
{
  const double s = static_cast<double>(k) / (n - 1);
  const double Z = 6.0 - 3.5 * s, x = -0.45 + 0.8 * s, y = 0.25 * std::sin(3.0 * s);
  const vpRotationMatrix R = vpRotationMatrix(vpRxyzVector(0.0, 0.0, vpMath::rad(15.0 * s))) *
                             vpRotationMatrix(vpRxyzVector(vpMath::rad(20.0 - 30.0 * s), vpMath::rad(10.0), 0.0));
  return vpHomogeneousMatrix(vpTranslationVector(x * Z, y * Z, Z), R);
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
} // namespace

TEST(vpAprilTagDetectorOptions, DefaultsAreValidAndBadFieldsThrow)
{
  vpAprilTagDetectorOptions o;
  EXPECT_NO_THROW(o.validate());
  EXPECT_EQ(o.family, vpDetectorAprilTag::TAG_36h11);
  EXPECT_EQ(o.decimation, 1.0);
  EXPECT_EQ(o.threads, 1);
  EXPECT_TRUE(o.refineEdges);
  EXPECT_FALSE(o.useRoi);
  auto bad = [](void (*change)(vpAprilTagDetectorOptions &)) {
    vpAprilTagDetectorOptions b;
    change(b);
    EXPECT_THROW(b.validate(), vpException);
  };
  bad([](vpAprilTagDetectorOptions &b) { b.decimation = 0.5; });
  bad([](vpAprilTagDetectorOptions &b) { b.decimation = std::numeric_limits<double>::quiet_NaN(); });
  bad([](vpAprilTagDetectorOptions &b) { b.threads = 0; });
  bad([](vpAprilTagDetectorOptions &b) { b.roiDecimation = 9.0; });
  bad([](vpAprilTagDetectorOptions &b) { b.roiMarginPx = -1.0; });
  bad([](vpAprilTagDetectorOptions &b) { b.roiGrowth = std::numeric_limits<double>::infinity(); });
  bad([](vpAprilTagDetectorOptions &b) { b.roiMinSide = 4.0; });
  bad([](vpAprilTagDetectorOptions &b) { b.roiMaxAge = 0; });
  // 15: no enumerator, but a value of the enum's range (its enumerators span 4 bits): loading it is defined.
  bad([](vpAprilTagDetectorOptions &b) { b.family = static_cast<vpDetectorAprilTag::vpAprilTagFamily>(15); });

  // A refused options set leaves the detector as it was.
  vpAprilTagFeatureDetector detector(kCam, kTag);
  vpAprilTagDetectorOptions b;
  b.useRoi = true;
  b.threads = -3;
  EXPECT_THROW(detector.setOptions(b), vpException);
  EXPECT_FALSE(detector.getOptions().useRoi);
  EXPECT_THROW(vpAprilTagFeatureDetector(kCam, kTag, b), vpException);
  EXPECT_THROW(detector.setRoiHint(vpImagePoint(10, std::numeric_limits<double>::quiet_NaN()), 20.0), vpException);
  EXPECT_THROW(detector.setRoiHint(vpImagePoint(10, 10), 0.0), vpException);
}

// Over an approach sequence, the ROI detector (seeded by its own last detection) finds the tag in the ROI on every
// frame after the first, at the true centre and corners (full-image pixels) and at the full-frame result.
TEST(vpAprilTagFeatureDetector, RoiTrackingKeepsFullImageSubPixelResults)
{
  vpAprilTagRenderer renderer(kCam, kW, kH);
  renderer.setTarget(vpDetectorAprilTag::TAG_36h11, 0, kTag, kTarget);
  vpAprilTagFeatureDetector full(kCam, kTag);
  vpAprilTagDetectorOptions o;
  o.useRoi = true;
  vpAprilTagFeatureDetector roi(kCam, kTag, o);
  // Adaptive ROI decimation: boxes over 48 px (here from about 4 m on) are searched at decimation 2, then 3.
  o.adaptiveDecimationSide = 24.0;
  vpAprilTagFeatureDetector adaptive(kCam, kTag, o);
  vpImage<unsigned char> I;
  const int n = 40;
  int inRoi = 0, adaptiveInRoi = 0;
  std::vector<double> centreErr, fullCentreErr, cornerErr, agreement, adaptiveErr;
  double worstRange = 0.0;
  for (int k = 0; k < n; ++k) {
    const vpHomogeneousMatrix cMo = approachPose(k, n);
    renderer.render(cMo, I);
    vpAprilTagDetection df, dr;
    ASSERT_TRUE(full.detect(I, 0, df)) << "frame " << k;
    ASSERT_TRUE(roi.detect(I, 0, dr)) << "frame " << k;
    EXPECT_EQ(roi.getLastDetectionMode(),
              k == 0 ? vpAprilTagFeatureDetector::DETECTION_FULL_FRAME : vpAprilTagFeatureDetector::DETECTION_ROI)
        << "frame " << k;
    if (roi.getLastDetectionMode() == vpAprilTagFeatureDetector::DETECTION_ROI) {
      ++inRoi;
      const vpRect &r = roi.getLastRoi();
      EXPECT_LT(r.getWidth() * r.getHeight(), 0.5 * kW * kH) << "frame " << k;
      EXPECT_TRUE(r.isInside(dr.centre)) << "frame " << k;
    }
    const vpImagePoint truth = project(cMo, 0.0, 0.0);
    vpAprilTagDetection da;
    ASSERT_TRUE(adaptive.detect(I, 0, da)) << "frame " << k;
    adaptiveInRoi += adaptive.getLastDetectionMode() == vpAprilTagFeatureDetector::DETECTION_ROI ? 1 : 0;
    adaptiveErr.push_back(vpImagePoint::distance(da.centre, truth));
    centreErr.push_back(vpImagePoint::distance(dr.centre, truth));
    fullCentreErr.push_back(vpImagePoint::distance(df.centre, truth));
    cornerErr.push_back(cornerError(dr, cMo));
    agreement.push_back(vpImagePoint::distance(dr.centre, df.centre));
    ASSERT_TRUE(dr.poseValid);
    const double trueRange = cMo.getTranslationVector().frobeniusNorm();
    worstRange = std::max(worstRange, std::fabs(dr.rangePose - trueRange) / trueRange);
    EXPECT_NEAR(dr.rangePose, df.rangePose, 0.01 * df.rangePose) << "frame " << k;
  }
  const double worstAgreement = *std::max_element(agreement.begin(), agreement.end());
  std::printf("[roi] %d/%d frames in the ROI; centre error median %.3f px (full frame %.3f), worst corner error "
              "%.3f px, worst ROI vs full-frame centre %.3f px, worst range error %.2f %%\n",
              inRoi, n, median(centreErr), median(fullCentreErr), *std::max_element(cornerErr.begin(), cornerErr.end()),
              worstAgreement, 100.0 * worstRange);
  std::printf("[roi] adaptive decimation: %d/%d frames in the ROI, centre error median %.3f px, worst %.3f px\n",
              adaptiveInRoi, n, median(adaptiveErr), *std::max_element(adaptiveErr.begin(), adaptiveErr.end()));
  EXPECT_EQ(adaptiveInRoi, n - 1);
  EXPECT_LE(median(adaptiveErr), 0.3);
  EXPECT_EQ(inRoi, n - 1);
  EXPECT_LE(median(centreErr), 0.3);
  EXPECT_LE(median(centreErr), median(fullCentreErr) + 0.05);
  EXPECT_LE(*std::max_element(cornerErr.begin(), cornerErr.end()), 1.0);
  EXPECT_LE(worstAgreement, 0.05); // measured 0.007 px
  EXPECT_LE(worstRange, 0.03);
}

// A caller's hint places the ROI; a hint beside the tag (ROI cutting through it, or missing it) falls back to the
// full frame, whose result is returned unchanged; without fallback the miss is reported.
TEST(vpAprilTagFeatureDetector, RoiHintAndFallbackToFullFrame)
{
  vpAprilTagRenderer renderer(kCam, kW, kH);
  renderer.setTarget(vpDetectorAprilTag::TAG_36h11, 0, kTag, kTarget);
  const vpHomogeneousMatrix cMo(vpTranslationVector(0.4, -0.2, 3.0), vpRotationMatrix(vpRxyzVector(0.2, 0.1, 0.3)));
  vpImage<unsigned char> I;
  renderer.render(cMo, I);
  const vpImagePoint truth = project(cMo, 0.0, 0.0);

  vpAprilTagFeatureDetector full(kCam, kTag);
  vpAprilTagDetection df;
  ASSERT_TRUE(full.detect(I, 0, df));

  vpAprilTagDetectorOptions o;
  o.useRoi = true;
  vpAprilTagFeatureDetector roi(kCam, kTag, o);
  vpAprilTagDetection d;
  // Hint at the true centre, radius grown around the tag's ~65 px box.
  roi.setRoiHint(truth + vpImagePoint(3.0, -4.0), 60.0);
  ASSERT_TRUE(roi.detect(I, 0, d));
  EXPECT_EQ(roi.getLastDetectionMode(), vpAprilTagFeatureDetector::DETECTION_ROI);
  EXPECT_GE(roi.getLastRoi().getWidth(), 120.0); // 2 x 60 + 1, origin moved down to a multiple of 8
  EXPECT_LE(roi.getLastRoi().getWidth(), 129.0);
  EXPECT_LT(vpImagePoint::distance(d.centre, truth), 0.3);
  EXPECT_LT(vpImagePoint::distance(d.centre, df.centre), 0.1);

  // ROI far from the tag: nothing there, the full frame gives the tag.
  roi.resetRoi();
  roi.setRoiHint(vpImagePoint(40.0, 40.0), 35.0);
  ASSERT_TRUE(roi.detect(I, 0, d));
  EXPECT_EQ(roi.getLastDetectionMode(), vpAprilTagFeatureDetector::DETECTION_ROI_FULL_FRAME);
  EXPECT_LT(vpImagePoint::distance(d.centre, df.centre), 1e-9);

  // ROI cutting through the tag: a tag cut by the ROI edge is not accepted, the full frame gives the true one.
  roi.resetRoi();
  roi.setRoiHint(truth + vpImagePoint(0.0, 45.0), 40.0);
  ASSERT_TRUE(roi.detect(I, 0, d));
  EXPECT_EQ(roi.getLastDetectionMode(), vpAprilTagFeatureDetector::DETECTION_ROI_FULL_FRAME);
  EXPECT_LT(vpImagePoint::distance(d.centre, df.centre), 1e-9);

  // Without fallback the miss is a miss; a hint serves one image only (next: the last detection, here none).
  o.fallbackFullFrame = false;
  roi.setOptions(o);
  roi.setRoiHint(vpImagePoint(40.0, 40.0), 35.0);
  EXPECT_FALSE(roi.detect(I, 0, d));
  EXPECT_EQ(roi.getLastDetectionMode(), vpAprilTagFeatureDetector::DETECTION_ROI_MISSED);
  EXPECT_TRUE(roi.detect(I, 0, d));
  EXPECT_EQ(roi.getLastDetectionMode(), vpAprilTagFeatureDetector::DETECTION_FULL_FRAME);
  // Another id is not in the image: the ROI seeded by tag 0 misses it.
  EXPECT_FALSE(roi.detect(I, 7, d));
}

// Decimated full-frame fallback still gives sub-pixel corners (edge refinement on the full-resolution image), and
// the measurement keeps the options when the tag changes.
TEST(vpAprilTagMeasurement, KeepsDetectorOptionsAcrossTagChanges)
{
  vpAprilTagMeasurement cam(kCam, kW, kH);
  vpAprilTagDetectorOptions o;
  o.useRoi = true;
  o.decimation = 2.0;
  cam.setDetectorOptions(o);
  cam.setTag(kTag);
  EXPECT_TRUE(cam.getDetector().getOptions().useRoi);
  EXPECT_EQ(cam.getDetector().getOptions().decimation, 2.0);
  const vpHomogeneousMatrix wMo = vpAprilTagMeasurement::targetPose(vpColVector({4.0, 0.3, -1.0}));
  std::vector<double> err;
  int roiFrames = 0;
  for (int k = 0; k < 10; ++k) {
    // Camera looking along +x_W: x_C = -y_W (right), y_C = -z_W (down), z_C = x_W; moving towards the target.
    vpRotationMatrix wRc;
    wRc[0][2] = 1.0;
    wRc[1][0] = -1.0;
    wRc[2][1] = -1.0;
    wRc[0][0] = wRc[1][1] = wRc[2][2] = 0.0;
    const vpHomogeneousMatrix wMc(vpTranslationVector(0.1 * k, 0.0, -1.0), wRc);
    const vpAprilTagMeasurementResult &m = cam.measure(wMc, wMo);
    ASSERT_TRUE(m.valid) << "frame " << k;
    err.push_back(std::hypot(m.u - m.trueU, m.v - m.trueV));
    roiFrames += m.roi ? 1 : 0;
  }
  std::printf("[measurement] %d/10 frames in the ROI, centre error median %.3f px\n", roiFrames, median(err));
  EXPECT_EQ(roiFrames, 9);
  EXPECT_LE(median(err), 0.3);
}
