/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/sphere/vpFeatureSphereSO3.h>

#include <cmath>
#include <iostream>

#include <visp3/core/vpDisplay.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/visual_features/vpFeatureException.h>

namespace {
void checkRange(double range)
{
  // 1/r enters the interaction matrix: a denormal range would make it infinite.
  if (!std::isfinite(range) || !(range > 0.0) || !std::isfinite(1.0 / range)) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureSphereSO3: the range must be finite, > 0 and have a finite inverse");
  }
}

// Converts the vpException of vpSphereSO3 into the feature framework's exception type.
template <typename F> vpSphereSO3 makeElement(F &&f)
{
  try {
    return f();
  } catch (const vpFeatureException &) {
    throw;
  } catch (const vpException &e) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             std::string("vpFeatureSphereSO3: ") + e.getStringMessage());
  }
}

template <typename ImageT>
void displayImpl(const vpSphereSO3 &q, const vpCameraParameters &cam, const ImageT &I, const vpColor &color,
                 unsigned int thickness)
{
  const vpColVector n = q.bearing();
  if (!(n[2] > 1e-9)) {
    return; // behind or beside the camera: no pixel
  }
  vpImagePoint ip;
  vpMeterPixelConversion::convertPoint(cam, n[0] / n[2], n[1] / n[2], ip);
  if (!std::isfinite(ip.get_u()) || !std::isfinite(ip.get_v())) {
    return;
  }
  vpDisplay::displayCross(I, ip, 15, color, thickness);
}
} // namespace

vpFeatureSphereSO3::vpFeatureSphereSO3() : vpBasicFeature(), m_q()
{
  init();
}

vpFeatureSphereSO3 &vpFeatureSphereSO3::operator=(const vpFeatureSphereSO3 &other)
{
  if (this != &other) {
    vpBasicFeature::operator=(other);
    m_q = other.m_q;
  }
  return *this;
}

void vpFeatureSphereSO3::init()
{
  dim_s = 3;
  nbParameters = 1; // bearing and range are always set together by buildFrom()
  s.resize(dim_s);
  if (flags == nullptr) {
    flags = new bool[nbParameters]; // vpBasicFeature owns and deletes it
  }
  setState(vpSphereSO3(), 1.0);
}

void vpFeatureSphereSO3::setState(const vpSphereSO3 &q, double range)
{
  const vpColVector a = q.boxminus(vpSphereSO3());
  m_q = q;
  s[0] = a[0];
  s[1] = a[1];
  s[2] = range;
  for (unsigned int i = 0; i < nbParameters; ++i) {
    flags[i] = true;
  }
}

void vpFeatureSphereSO3::buildFrom(const vpPoint &P)
{
  vpColVector cP(3);
  cP[0] = P.get_X();
  cP[1] = P.get_Y();
  cP[2] = P.get_Z();
  const double r = std::hypot(cP[0], cP[1], cP[2]); // no overflow for large coordinates
  if (!std::isfinite(r) || !(r > 0.0)) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureSphereSO3::buildFrom(vpPoint): camera-frame point is zero or non-finite");
  }
  buildFrom(cP, r);
}

void vpFeatureSphereSO3::buildFrom(double x, double y, double Z)
{
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(Z) || !(Z > 0.0)) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureSphereSO3::buildFrom(x, y, Z): values must be finite and Z > 0");
  }
  const vpSphereSO3 q = makeElement([&] { return vpSphereSO3::fromImagePoint(x, y); });
  const double r = Z * std::sqrt(x * x + y * y + 1.0);
  checkRange(r);
  setState(q, r);
}

void vpFeatureSphereSO3::buildFrom(const vpColVector &bearing, double range)
{
  checkRange(range);
  const vpSphereSO3 q = makeElement([&] { return vpSphereSO3::fromBearing(bearing); });
  setState(q, range);
}

void vpFeatureSphereSO3::buildFrom(const vpSphereSO3 &q, double range)
{
  checkRange(range);
  setState(q, range);
}

void vpFeatureSphereSO3::buildFrom(const vpImagePoint &ip, const vpCameraParameters &cam, double range)
{
  checkRange(range);
  const vpSphereSO3 q = makeElement([&] { return vpSphereSO3::fromPixel(ip, cam); });
  setState(q, range);
}

vpFeatureSphereSO3 *vpFeatureSphereSO3::duplicate() const
{
  return new vpFeatureSphereSO3();
}

vpColVector vpFeatureSphereSO3::error(const vpBasicFeature &s_star, unsigned int select)
{
  const auto *desired = dynamic_cast<const vpFeatureSphereSO3 *>(&s_star);
  if (desired == nullptr) {
    throw vpFeatureException(vpFeatureException::badInitializationError,
                             "vpFeatureSphereSO3::error: the desired feature must be a vpFeatureSphereSO3");
  }
  // e = -(q* [-] q): expressed in the tangent plane of the CURRENT bearing, like interaction().
  const vpColVector a = desired->m_q.boxminus(m_q);
  vpColVector e(getDimension(select));
  unsigned int row = 0;
  if (select & selectTangent1()) {
    e[row++] = -a[0];
  }
  if (select & selectTangent2()) {
    e[row++] = -a[1];
  }
  if (select & selectRange()) {
    e[row++] = s[2] - desired->s[2];
  }
  return e;
}

vpMatrix vpFeatureSphereSO3::interaction(unsigned int select)
{
  const vpColVector n = m_q.bearing();
  const vpMatrix N = m_q.tangentBasis();
  const double r = s[2];
  vpMatrix L(getDimension(select), 6);
  unsigned int row = 0;
  for (unsigned int k = 0; k < 2; ++k) {
    if (!(select & FEATURE_LINE[k])) {
      continue;
    }
    // t = N_k; row = [ -(N_k^T [n]x) / r , -N_k^T ] and N_k^T [n]x v = N_k . (n x v) = (N_k x n) . v
    const double tx = N[0][k], ty = N[1][k], tz = N[2][k];
    const double cx = ty * n[2] - tz * n[1];
    const double cy = tz * n[0] - tx * n[2];
    const double cz = tx * n[1] - ty * n[0];
    L[row][0] = -cx / r;
    L[row][1] = -cy / r;
    L[row][2] = -cz / r;
    L[row][3] = -tx;
    L[row][4] = -ty;
    L[row][5] = -tz;
    ++row;
  }
  if (select & selectRange()) {
    L[row][0] = -n[0];
    L[row][1] = -n[1];
    L[row][2] = -n[2];
    L[row][3] = 0.0;
    L[row][4] = 0.0;
    L[row][5] = 0.0;
  }
  return L;
}

void vpFeatureSphereSO3::print(unsigned int select) const
{
  const vpColVector n = m_q.bearing();
  std::cout << "SphereSO3:";
  if (select & selectTangent1()) {
    std::cout << " a1=" << s[0];
  }
  if (select & selectTangent2()) {
    std::cout << " a2=" << s[1];
  }
  if (select & selectRange()) {
    std::cout << " r=" << s[2];
  }
  std::cout << " n=(" << n[0] << ", " << n[1] << ", " << n[2] << ")" << std::endl;
}

void vpFeatureSphereSO3::display(const vpCameraParameters &cam, const vpImage<unsigned char> &I, const vpColor &color,
                                 unsigned int thickness) const
{
  displayImpl(m_q, cam, I, color, thickness);
}

void vpFeatureSphereSO3::display(const vpCameraParameters &cam, const vpImage<vpRGBa> &I, const vpColor &color,
                                 unsigned int thickness) const
{
  displayImpl(m_q, cam, I, color, thickness);
}

unsigned int vpFeatureSphereSO3::selectTangent1()
{
  return FEATURE_LINE[0];
}
unsigned int vpFeatureSphereSO3::selectTangent2()
{
  return FEATURE_LINE[1];
}
unsigned int vpFeatureSphereSO3::selectTangent()
{
  return FEATURE_LINE[0] | FEATURE_LINE[1];
}
unsigned int vpFeatureSphereSO3::selectRange()
{
  return FEATURE_LINE[2];
}
