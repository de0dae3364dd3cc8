/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/sphere/vpFeatureBuilderSphereSO3.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/visual_features/vpFeatureException.h>

void vpFeatureBuilderSphereSO3::create(vpFeatureSphereSO3 &s, const vpPoint &P)
{
  s.buildFrom(P);
}

void vpFeatureBuilderSphereSO3::create(vpFeatureSphereSO3 &s, const vpCameraParameters &cam, const vpImagePoint &ip,
                                       double range)
{
  s.buildFrom(ip, cam, range);
}

double vpFeatureBuilderSphereSO3::rangeFromApparentSize(const vpCameraParameters &cam, const vpImagePoint &centre,
                                                        const std::vector<vpImagePoint> &corners, double size)
{
  if (!std::isfinite(size) || !(size > 0.0)) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureBuilderSphereSO3: the target size must be finite and > 0");
  }
  if (corners.size() < 2) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureBuilderSphereSO3: at least 2 outline pixels are needed");
  }
  double umin = std::numeric_limits<double>::infinity(), vmin = umin;
  double umax = -umin, vmax = -umin;
  for (const vpImagePoint &c : corners) {
    if (!std::isfinite(c.get_u()) || !std::isfinite(c.get_v())) {
      throw vpFeatureException(vpFeatureException::badInitializationError,
                               "vpFeatureBuilderSphereSO3: non-finite outline pixel");
    }
    umin = std::min(umin, c.get_u());
    umax = std::max(umax, c.get_u());
    vmin = std::min(vmin, c.get_v());
    vmax = std::max(vmax, c.get_v());
  }
  const double px = cam.get_px(), py = cam.get_py();
  if (!std::isfinite(px) || !std::isfinite(py) || !(px > 0.0) || !(py > 0.0) || !std::isfinite(centre.get_u()) ||
      !std::isfinite(centre.get_v())) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureBuilderSphereSO3: invalid camera parameters or centre pixel");
  }
  const double extent = std::max((umax - umin) / px, (vmax - vmin) / py); // apparent size in normalized units
  if (!(extent > 0.0)) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureBuilderSphereSO3: degenerate (zero-size) outline");
  }
  double x = 0.0, y = 0.0;
  vpPixelMeterConversion::convertPoint(cam, centre, x, y);
  // rho = K^-1 (u, v, 1) = (x, y, 1): size / extent is the depth, |rho| turns it into the range.
  return std::sqrt(x * x + y * y + 1.0) * size / extent;
}

void vpFeatureBuilderSphereSO3::create(vpFeatureSphereSO3 &s, const vpCameraParameters &cam, const vpImagePoint &centre,
                                       const std::vector<vpImagePoint> &corners, double tagSize)
{
  const double r = rangeFromApparentSize(cam, centre, corners, tagSize);
  s.buildFrom(centre, cam, r);
}

void vpFeatureBuilderSphereSO3::create(vpFeatureSphereSO3 &s, const vpCameraParameters &cam,
                                       vpDetectorAprilTag &detector, size_t tagIndex, double tagSize,
                                       vpRangeMethod method)
{
  if (tagIndex >= detector.getNbObjects()) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureBuilderSphereSO3: tag index out of range of the detections");
  }
  if (!std::isfinite(tagSize) || !(tagSize > 0.0)) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureBuilderSphereSO3: the tag size must be finite and > 0");
  }
  const vpImagePoint centre = detector.getCog(tagIndex);
  if (method == RANGE_FROM_APPARENT_SIZE) {
    create(s, cam, centre, detector.getPolygon(tagIndex), tagSize);
    return;
  }
  vpHomogeneousMatrix cMo;
  if (!detector.getPose(tagIndex, tagSize, cam, cMo)) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureBuilderSphereSO3: tag pose estimation failed");
  }
  const vpTranslationVector t = cMo.getTranslationVector();
  const double r = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  s.buildFrom(centre, cam, r);
}
