/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/apriltag/vpAprilTagFeatureDetector.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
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
    throw vpException(vpException::badValue,
                      "%s: focal lengths px = %.15g, py = %.15g must be finite in (0, %.15g] pixels", what, px, py,
                      maxFocal);
  if (!(std::fabs(u0) <= maxPrincipalPoint) || !(std::fabs(v0) <= maxPrincipalPoint))
    throw vpException(vpException::badValue,
                      "%s: principal point u0 = %.15g, v0 = %.15g must be finite, |.| <= %.15g pixels", what, u0, v0,
                      maxPrincipalPoint);
}

vpAprilTagFeatureDetector::vpAprilTagFeatureDetector(const vpCameraParameters &cam, double tagSize,
                                                     vpDetectorAprilTag::vpAprilTagFamily family)
    : m_cam(cam), m_tagSize(tagSize), m_detector(family)
{
  checkCamera(cam, "vpAprilTagFeatureDetector");
  if (!(tagSize >= minTagSize && tagSize <= maxTagSize))
    throw vpException(vpException::badValue, "vpAprilTagFeatureDetector: tag size %.15g m is not in [%.15g, %.15g] m",
                      tagSize, minTagSize, maxTagSize);
  m_options.family = family;
  m_options.validate();
  applyOptions();
}

vpAprilTagFeatureDetector::vpAprilTagFeatureDetector(const vpCameraParameters &cam, double tagSize,
                                                     const vpAprilTagDetectorOptions &options)
    : vpAprilTagFeatureDetector(cam, tagSize, options.family)
{
  setOptions(options);
}

void vpAprilTagFeatureDetector::applyOptions()
{
  m_detector.setAprilTagNbThreads(m_options.threads);
  m_detector.setAprilTagRefineEdges(m_options.refineEdges);
  m_currentDecimation = static_cast<float>(m_options.decimation);
  m_detector.setAprilTagQuadDecimate(m_currentDecimation);
}

void vpAprilTagFeatureDetector::setOptions(const vpAprilTagDetectorOptions &options)
{
  options.validate();
  if (options.family != m_options.family)
    m_detector = vpDetectorAprilTag(options.family);
  m_options = options;
  applyOptions();
  resetRoi();
}

void vpAprilTagFeatureDetector::setRoiHint(const vpImagePoint &centre, double radius)
{
  if (!std::isfinite(centre.get_u()) || !std::isfinite(centre.get_v()) || !std::isfinite(radius) || radius <= 0.0)
    throw vpException(
        vpException::badValue,
        "vpAprilTagFeatureDetector::setRoiHint: centre (%.15g, %.15g) must be finite and radius %.15g finite "
        "and > 0",
        centre.get_u(), centre.get_v(), radius);
  m_hasHint = true;
  m_hintCentre = centre;
  m_hintRadius = radius;
}

void vpAprilTagFeatureDetector::resetRoi()
{
  m_hasHint = m_hasTrack = m_hasPrevTrack = false;
  m_trackAge = 0;
}

void vpAprilTagFeatureDetector::detectIn(const vpImage<unsigned char> &I, unsigned int u0, unsigned int v0, float dec)
{
  if (dec != m_currentDecimation) {
    m_detector.setAprilTagQuadDecimate(dec);
    m_currentDecimation = dec;
  }
  if (!m_detector.detect(I))
    return;
  // The crop is the same camera with its principal point moved by the crop origin: same pose, same pixels.
  vpCameraParameters cam(m_cam.get_px(), m_cam.get_py(), m_cam.get_u0() - u0, m_cam.get_v0() - v0);
  const vpImagePoint origin(v0, u0);
  const std::vector<int> ids = m_detector.getTagsId();
  const std::vector<std::vector<vpImagePoint>> corners = m_detector.getTagsCorners();
  for (size_t i = 0; i < m_detector.getNbObjects(); ++i) {
    vpAprilTagDetection d;
    d.id = i < ids.size() ? ids[i] : -1;
    // The apriltag library puts pixel centres at +0.5 (pixel (0, 0) covers [0, 1]^2); ViSP puts them at integers.
    d.corners = corners[i];
    for (vpImagePoint &c : d.corners)
      c.set_uv(c.get_u() - 0.5, c.get_v() - 0.5);
    // Border of I: the image border, or a ROI edge that may cut the tag.
    bool nearBorder = false;
    for (const vpImagePoint &c : d.corners)
      nearBorder = nearBorder || c.get_u() < m_borderMargin || c.get_v() < m_borderMargin ||
                   c.get_u() > I.getWidth() - 1.0 - m_borderMargin || c.get_v() > I.getHeight() - 1.0 - m_borderMargin;
    if (nearBorder)
      continue;
    d.centre = diagonalIntersection(d.corners, m_detector.getCog(i) - vpImagePoint(0.5, 0.5));
    d.poseValid = m_detector.getPose(i, m_tagSize, cam, d.cMo);
    for (vpImagePoint &c : d.corners)
      c += origin;
    d.centre += origin;
    double x = 0.0, y = 0.0;
    vpPixelMeterConversion::convertPoint(m_cam, d.centre, x, y);
    const double nrm = std::sqrt(x * x + y * y + 1.0);
    d.bearing = vpColVector({x / nrm, y / nrm, 1.0 / nrm});
    d.rangePose = d.poseValid ? d.cMo.getTranslationVector().frobeniusNorm() : std::numeric_limits<double>::quiet_NaN();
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

bool vpAprilTagFeatureDetector::hasWanted(int id) const
{
  for (const vpAprilTagDetection &d : m_detections)
    if (id < 0 || d.id == id)
      return true;
  return false;
}

bool vpAprilTagFeatureDetector::roiFor(unsigned int W, unsigned int H, vpRect &roi) const
{
  vpImagePoint c;
  double h = 0.0;
  if (m_hasHint) {
    c = m_hintCentre;
    h = m_hintRadius;
  } else if (m_hasTrack && m_trackAge <= m_options.roiMaxAge) {
    c = m_trackCentre;
    if (m_options.roiPredictMotion && m_hasPrevTrack && m_trackAge == 1)
      c += m_trackCentre - m_prevTrackCentre;
    h = 0.5 * m_trackSide * (1.0 + m_options.roiGrowth) + m_options.roiMarginPx;
  } else {
    return false;
  }
  h = std::max(h, 0.5 * m_options.roiMinSide);
  // The origin on a multiple of 8 px: the library thresholds the image by 4 x 4 tiles from its origin (8 x 8 at
  // decimation 2), so the ROI sees the same tiles, hence the same pixels, as the full frame around the tag.
  const double u0 = std::max(0.0, 8.0 * std::floor((c.get_u() - h) / 8.0)),
               v0 = std::max(0.0, 8.0 * std::floor((c.get_v() - h) / 8.0));
  const double u1 = std::min(W - 1.0, std::ceil(c.get_u() + h)), v1 = std::min(H - 1.0, std::ceil(c.get_v() + h));
  // Too small to hold a tag (or entirely outside the image): no ROI.
  if (!(u1 - u0 + 1.0 >= minImageSide && v1 - v0 + 1.0 >= minImageSide))
    return false;
  roi = vpRect(u0, v0, u1 - u0 + 1.0, v1 - v0 + 1.0);
  return true;
}

void vpAprilTagFeatureDetector::track(int id)
{
  bool found = false;
  double umin = 0, umax = 0, vmin = 0, vmax = 0;
  for (const vpAprilTagDetection &d : m_detections) {
    if (id >= 0 && d.id != id)
      continue;
    for (const vpImagePoint &c : d.corners) {
      if (!found) {
        umin = umax = c.get_u();
        vmin = vmax = c.get_v();
        found = true;
      }
      umin = std::min(umin, c.get_u());
      umax = std::max(umax, c.get_u());
      vmin = std::min(vmin, c.get_v());
      vmax = std::max(vmax, c.get_v());
    }
  }
  if (!found) {
    m_hasPrevTrack = false;
    ++m_trackAge;
    return;
  }
  const vpImagePoint c(0.5 * (vmin + vmax), 0.5 * (umin + umax));
  m_hasPrevTrack = m_hasTrack && m_trackAge == 1;
  m_prevTrackCentre = m_trackCentre;
  m_hasTrack = true;
  m_trackCentre = c;
  m_trackSide = std::max(umax - umin, vmax - vmin);
  m_trackAge = 1;
}

double vpAprilTagFeatureDetector::adaptiveDecimation(double base) const
{
  if (m_options.adaptiveDecimationSide > 0.0 && m_hasTrack && m_trackAge <= 20 &&
      m_trackSide > 2.0 * m_options.adaptiveDecimationSide)
    return std::max(base, std::min(4.0, std::floor(m_trackSide / m_options.adaptiveDecimationSide)));
  return base;
}

void vpAprilTagFeatureDetector::run(const vpImage<unsigned char> &I, int id)
{
  const auto t0 = std::chrono::steady_clock::now();
  m_detections.clear();
  m_lastRoi = vpRect();
  m_lastMode = DETECTION_NONE;
  if (I.getSize() > 0) {
    checkImageSize(I.getWidth(), I.getHeight(), "vpAprilTagFeatureDetector::detect");
    vpRect roi;
    const bool useRoi = m_options.useRoi && roiFor(I.getWidth(), I.getHeight(), roi);
    m_hasHint = false; // a hint serves one image
    bool done = false;
    if (useRoi) {
      m_lastRoi = roi;
      const double dec = adaptiveDecimation(m_options.roiDecimation);
      const unsigned int u0 = static_cast<unsigned int>(roi.getLeft()), v0 = static_cast<unsigned int>(roi.getTop());
      const unsigned int w = static_cast<unsigned int>(roi.getWidth()), h = static_cast<unsigned int>(roi.getHeight());
      if (w == I.getWidth() && h == I.getHeight()) {
        detectIn(I, 0, 0, static_cast<float>(dec));
      } else {
        m_crop.I.resize(h, w, false);
        for (unsigned int r = 0; r < h; ++r)
          std::memcpy(m_crop.I[r], I[v0 + r] + u0, w);
        detectIn(m_crop.I, u0, v0, static_cast<float>(dec));
      }
      done = hasWanted(id);
      m_lastMode = done ? DETECTION_ROI : DETECTION_ROI_MISSED;
      if (!done)
        m_detections.clear();
    }
    if (!done && (!useRoi || m_options.fallbackFullFrame)) {
      detectIn(I, 0, 0, static_cast<float>(adaptiveDecimation(m_options.decimation)));
      m_lastMode = useRoi ? DETECTION_ROI_FULL_FRAME : DETECTION_FULL_FRAME;
    }
    track(id);
  }
  m_lastMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

const std::vector<vpAprilTagDetection> &vpAprilTagFeatureDetector::detect(const vpImage<unsigned char> &I)
{
  run(I, -1);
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
  run(I, id);
  const vpAprilTagDetection *first = nullptr;
  int matches = 0;
  for (const vpAprilTagDetection &det : m_detections)
    if (id < 0 || det.id == id) {
      first = first ? first : &det;
      ++matches;
    }
  // Several tags of the requested id: which one is the target cannot be told, the frame is an outage.
  if (!first || (id >= 0 && matches > 1))
    return false;
  d = *first;
  return true;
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
