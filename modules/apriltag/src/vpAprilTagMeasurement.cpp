/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/apriltag/vpAprilTagMeasurement.h>

#include <chrono>
#include <cmath>
#include <limits>

#include <visp3/core/vpException.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/visual_features/vpFeatureException.h>

namespace {
constexpr double kDefaultTag = 1.0;
constexpr double kDefaultTarget = 1.5;
} // namespace

vpAprilTagMeasurement::vpAprilTagMeasurement(const vpCameraParameters &cam, unsigned int width, unsigned int height)
    : m_renderer(cam, width, height), m_detector(cam, kDefaultTag)
{
  m_renderer.setTarget(vpDetectorAprilTag::TAG_36h11, 0, kDefaultTag, kDefaultTarget);
  m_renderer.setBackground("", 30.0, 3.0);
}

void vpAprilTagMeasurement::setTag(double tagSize, int id)
{
  if (!std::isfinite(tagSize) || tagSize <= 0.0)
    throw vpException(vpException::badValue, "vpAprilTagMeasurement::setTag: tag size must be finite and > 0");
  vpAprilTagDetectorOptions o = m_detector.getOptions();
  o.family = vpDetectorAprilTag::TAG_36h11;
  vpAprilTagFeatureDetector detector(m_renderer.getCameraParameters(), tagSize, o);
  detector.setBorderMargin(m_detector.getBorderMargin());
  m_renderer.setTarget(vpDetectorAprilTag::TAG_36h11, id, tagSize, 1.5 * tagSize); // throws before any change
  m_detector = detector;
}

void vpAprilTagMeasurement::setTagSize(double tagSize)
{
  vpAprilTagDetectorOptions o = m_detector.getOptions();
  o.family = m_renderer.getFamily();
  vpAprilTagFeatureDetector detector(m_renderer.getCameraParameters(), tagSize, o); // throws
  detector.setBorderMargin(m_detector.getBorderMargin());
  m_detector = detector;
}

void vpAprilTagMeasurement::setDetectorOptions(const vpAprilTagDetectorOptions &options)
{
  options.validate();
  if (options.family != m_renderer.getFamily())
    throw vpException(vpException::badValue,
                      "vpAprilTagMeasurement::setDetectorOptions: the family must be the rendered tag's");
  m_detector.setOptions(options);
}

vpHomogeneousMatrix vpAprilTagMeasurement::targetPose(const vpColVector &p_W, double yaw)
{
  if (p_W.size() != 3)
    throw vpException(vpException::dimensionError, "vpAprilTagMeasurement::targetPose: p_W must have 3 elements");
  // O axes in W for yaw 0: x_O = -y_W (viewer's right), y_O = -z_W (down), z_O = +x_W (away from the viewer).
  const vpRotationMatrix wRo0{0, 0, 1, -1, 0, 0, 0, -1, 0};
  const vpRotationMatrix wRo = vpRotationMatrix(vpRzyxVector(yaw, 0.0, 0.0)) * wRo0;
  return vpHomogeneousMatrix(vpTranslationVector(p_W[0], p_W[1], p_W[2]), wRo);
}

const vpAprilTagMeasurementResult &vpAprilTagMeasurement::measure(const vpHomogeneousMatrix &wMc,
                                                                  const vpHomogeneousMatrix &wMo)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const vpHomogeneousMatrix cMo = wMc.inverse() * wMo;
  vpAprilTagMeasurementResult r;

  // Truth from the poses.
  const vpTranslationVector t = cMo.getTranslationVector();
  r.trueRange = t.frobeniusNorm();
  r.trueBearing = vpColVector({t[0] / r.trueRange, t[1] / r.trueRange, t[2] / r.trueRange});
  r.trueInFront = t[2] > 0.0;
  r.trueU = r.trueV = nan;
  if (r.trueInFront) {
    vpMeterPixelConversion::convertPoint(m_renderer.getCameraParameters(), t[0] / t[2], t[1] / t[2], r.trueU, r.trueV);
    r.trueInImage =
        r.trueU >= 0.0 && r.trueU <= m_renderer.getWidth() && r.trueV >= 0.0 && r.trueV <= m_renderer.getHeight();
  }

  const auto t0 = std::chrono::steady_clock::now();
  m_renderer.render(cMo, m_I);
  r.renderMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  vpAprilTagDetection d;
  const bool found = m_detector.detect(m_I, m_renderer.getTagId(), d);
  r.detectMs = m_detector.getLastDetectionTime();
  r.roi = m_detector.getLastDetectionMode() == vpAprilTagFeatureDetector::DETECTION_ROI;
  r.u = r.v = r.range = r.rangePose = r.rangeSize = nan;
  r.bearing = vpColVector(3, nan);
  if (found) {
    const double range =
        (m_method == vpFeatureBuilderSphereSO3::RANGE_FROM_POSE && d.poseValid) ? d.rangePose : d.rangeSize;
    if (std::isfinite(range) && range > 0.0) {
      r.valid = true;
      r.id = d.id;
      r.u = d.centre.get_u();
      r.v = d.centre.get_v();
      r.bearing = d.bearing;
      r.range = range;
      r.rangePose = d.rangePose;
      r.rangeSize = d.rangeSize;
      m_detection = d;
    }
  }
  m_result = r;
  return m_result;
}

void vpAprilTagMeasurement::buildFeature(vpFeatureSphereSO3 &s) const
{
  if (!m_result.valid)
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpAprilTagMeasurement: the last measurement is not valid (tag not detected)");
  vpFeatureBuilderSphereSO3::create(s, m_renderer.getCameraParameters(), vpImagePoint(m_result.v, m_result.u),
                                    m_result.range);
}
