/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/rendering/vpAprilTagFeatureDetector.h>

#include <chrono>
#include <cmath>
#include <limits>

#include <visp3/core/vpException.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/visual_features/vpFeatureException.h>

namespace {
// The image of a square's centre is the intersection of the imaged diagonals (a homography preserves incidence).
// vpDetectorBase::getCog() is the mean of the corners, which is off by several pixels on a tilted tag.
vpImagePoint diagonalIntersection(const std::vector<vpImagePoint> &c, const vpImagePoint &fallback)
{
  if (c.size() != 4)
    return fallback;
  // Homogeneous lines through corners 0-2 and 1-3, their cross product is the intersection.
  auto h = [](const vpImagePoint &p) { return vpColVector({p.get_u(), p.get_v(), 1.0}); };
  const vpColVector l1 = vpColVector::crossProd(h(c[0]), h(c[2]));
  const vpColVector l2 = vpColVector::crossProd(h(c[1]), h(c[3]));
  const vpColVector x = vpColVector::crossProd(l1, l2);
  if (!(std::fabs(x[2]) > 1e-12))
    return fallback;
  const double u = x[0] / x[2], v = x[1] / x[2];
  if (!std::isfinite(u) || !std::isfinite(v))
    return fallback;
  return vpImagePoint(v, u);
}
} // namespace

void vpAprilTagFeatureDetector::checkImageSize(unsigned int width, unsigned int height, const char *what)
{
  if (width < minImageSide || height < minImageSide || width > maxImageSide || height > maxImageSide ||
      static_cast<unsigned long long>(width) * height > maxImagePixels)
    throw vpException(vpException::badValue,
                      "%s: image size %ux%u is not supported (each side in [%u, %u], at most %llu pixels)", what, width,
                      height, minImageSide, maxImageSide, maxImagePixels);
}

void vpAprilTagFeatureDetector::checkCamera(const vpCameraParameters &cam, const char *what)
{
  const double px = cam.get_px(), py = cam.get_py(), u0 = cam.get_u0(), v0 = cam.get_v0();
  if (!(px > 0.0 && px <= maxFocal) || !(py > 0.0 && py <= maxFocal))
    throw vpException(vpException::badValue, "%s: focal lengths px = %g, py = %g must be finite in (0, %g] pixels",
                      what, px, py, maxFocal);
  if (!(std::fabs(u0) <= maxPrincipalPoint) || !(std::fabs(v0) <= maxPrincipalPoint))
    throw vpException(vpException::badValue, "%s: principal point u0 = %g, v0 = %g must be finite, |.| <= %g pixels",
                      what, u0, v0, maxPrincipalPoint);
}

vpAprilTagFeatureDetector::vpAprilTagFeatureDetector(const vpCameraParameters &cam, double tagSize,
                                                     vpDetectorAprilTag::vpAprilTagFamily family)
    : m_cam(cam), m_tagSize(tagSize), m_detector(family)
{
  checkCamera(cam, "vpAprilTagFeatureDetector");
  if (!(tagSize >= minTagSize && tagSize <= maxTagSize))
    throw vpException(vpException::badValue, "vpAprilTagFeatureDetector: tag size %g m is not in [%g, %g] m", tagSize,
                      minTagSize, maxTagSize);
  m_detector.setAprilTagNbThreads(1);
}

const std::vector<vpAprilTagDetection> &vpAprilTagFeatureDetector::detect(const vpImage<unsigned char> &I)
{
  const auto t0 = std::chrono::steady_clock::now();
  m_detections.clear();
  if (I.getSize() > 0)
    checkImageSize(I.getWidth(), I.getHeight(), "vpAprilTagFeatureDetector::detect");
  if (I.getSize() > 0 && m_detector.detect(I)) {
    const std::vector<int> ids = m_detector.getTagsId();
    const std::vector<std::vector<vpImagePoint>> corners = m_detector.getTagsCorners();
    for (size_t i = 0; i < m_detector.getNbObjects(); ++i) {
      vpAprilTagDetection d;
      d.id = i < ids.size() ? ids[i] : -1;
      // The apriltag library puts pixel centres at +0.5 (pixel (0, 0) covers [0, 1]^2); ViSP puts them at integers.
      d.corners = corners[i];
      for (vpImagePoint &c : d.corners)
        c.set_uv(c.get_u() - 0.5, c.get_v() - 0.5);
      bool nearBorder = false;
      for (const vpImagePoint &c : d.corners)
        nearBorder = nearBorder || c.get_u() < m_borderMargin || c.get_v() < m_borderMargin ||
                     c.get_u() > I.getWidth() - 1.0 - m_borderMargin ||
                     c.get_v() > I.getHeight() - 1.0 - m_borderMargin;
      if (nearBorder)
        continue;
      d.centre = diagonalIntersection(d.corners, m_detector.getCog(i) - vpImagePoint(0.5, 0.5));
      double x = 0.0, y = 0.0;
      vpPixelMeterConversion::convertPoint(m_cam, d.centre, x, y);
      const double nrm = std::sqrt(x * x + y * y + 1.0);
      d.bearing = vpColVector({x / nrm, y / nrm, 1.0 / nrm});
      d.poseValid = m_detector.getPose(i, m_tagSize, m_cam, d.cMo);
      d.rangePose =
          d.poseValid ? d.cMo.getTranslationVector().frobeniusNorm() : std::numeric_limits<double>::quiet_NaN();
      if (!std::isfinite(d.rangePose) || d.rangePose <= 0.0) {
        d.poseValid = false;
        d.rangePose = std::numeric_limits<double>::quiet_NaN();
      }
      try {
        d.rangeSize = vpFeatureBuilderSphereSO3::rangeFromApparentSize(m_cam, d.centre, d.corners, m_tagSize);
      } catch (const vpException &) {
        d.rangeSize = std::numeric_limits<double>::quiet_NaN(); // degenerate box: not usable
      }
      m_detections.push_back(d);
    }
  }
  m_lastMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return m_detections;
}

void vpAprilTagFeatureDetector::setBorderMargin(double px)
{
  if (!std::isfinite(px) || px < 0.0)
    throw vpException(vpException::badValue, "vpAprilTagFeatureDetector: border margin must be finite and >= 0");
  m_borderMargin = px;
}

bool vpAprilTagFeatureDetector::detect(const vpImage<unsigned char> &I, int id, vpAprilTagDetection &d)
{
  for (const vpAprilTagDetection &det : detect(I)) {
    if (id < 0 || det.id == id) {
      d = det;
      return true;
    }
  }
  return false;
}

void vpAprilTagFeatureDetector::buildFeature(const vpAprilTagDetection &d, vpFeatureSphereSO3 &s,
                                             vpFeatureBuilderSphereSO3::vpRangeMethod method) const
{
  double r = d.rangeSize;
  if (method == vpFeatureBuilderSphereSO3::RANGE_FROM_POSE && d.poseValid)
    r = d.rangePose;
  if (!std::isfinite(r) || r <= 0.0)
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpAprilTagFeatureDetector: detection has no valid range");
  vpFeatureBuilderSphereSO3::create(s, m_cam, d.centre, r);
}
