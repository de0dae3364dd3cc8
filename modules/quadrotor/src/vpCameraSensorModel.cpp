#include <visp3/quadrotor/vpCameraSensorModel.h>

#include <cmath>

#include <visp3/core/vpException.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPixelMeterConversion.h>

vpCameraSensorModel::vpCameraSensorModel(const vpCameraParameters &cam, unsigned int width, unsigned int height,
                                         const vpColVector &p_BC, double tiltDeg)
    : m_cam(cam), m_width(width), m_height(height), m_bMc(), m_pixelNoise(0.0), m_rangeNoise(0.0),
      m_dropoutFraction(0.0), m_burst(1), m_latency(0), m_rng(0), m_normal(0.0, 1.0), m_uniform(0.0, 1.0),
      m_burstRemaining(0), m_step(0), m_delay()
{
  if (width == 0 || height == 0) {
    throw vpException(vpException::badValue, "vpCameraSensorModel: image size must be > 0");
  }
  if (!(cam.get_px() > 0.0) || !(cam.get_py() > 0.0) || !std::isfinite(cam.get_u0()) || !std::isfinite(cam.get_v0())) {
    throw vpException(vpException::badValue, "vpCameraSensorModel: invalid intrinsics");
  }
  if (p_BC.size() != 3 || !std::isfinite(p_BC[0]) || !std::isfinite(p_BC[1]) || !std::isfinite(p_BC[2])) {
    throw vpException(vpException::badValue, "vpCameraSensorModel: p_BC must be a finite 3-vector");
  }
  if (!std::isfinite(tiltDeg) || std::fabs(tiltDeg) >= 90.0) {
    throw vpException(vpException::badValue, "vpCameraSensorModel: camera tilt must be in (-90, 90) deg");
  }
  const vpRotationMatrix R0{0, 0, 1, -1, 0, 0, 0, -1, 0}; // R_BC of the untilted front camera
  const vpRotationMatrix Rtilt(vpThetaUVector(0.0, -vpMath::rad(tiltDeg), 0.0));
  m_bMc.buildFrom(vpTranslationVector(p_BC[0], p_BC[1], p_BC[2]), Rtilt * R0);
}

void vpCameraSensorModel::setPixelNoise(double sigmaPx)
{
  if (!std::isfinite(sigmaPx) || sigmaPx < 0.0 || sigmaPx > 1e6)
    throw vpException(vpException::badValue, "vpCameraSensorModel: pixel_noise %.15g must be in [0, 1e6] px", sigmaPx);
  m_pixelNoise = sigmaPx;
}

void vpCameraSensorModel::setRangeNoise(double sigmaRel)
{
  if (!std::isfinite(sigmaRel) || sigmaRel < 0.0 || sigmaRel > 1e3)
    throw vpException(vpException::badValue, "vpCameraSensorModel: range_noise %.15g must be in [0, 1e3]", sigmaRel);
  m_rangeNoise = sigmaRel;
}

void vpCameraSensorModel::setDropout(double fraction, unsigned int burst)
{
  if (!std::isfinite(fraction) || fraction < 0.0 || fraction >= 1.0)
    throw vpException(vpException::badValue, "vpCameraSensorModel: dropout must be in [0, 1)");
  if (burst < 1)
    throw vpException(vpException::badValue, "vpCameraSensorModel: dropout burst must be >= 1");
  m_dropoutFraction = fraction;
  m_burst = burst;
}

void vpCameraSensorModel::setLatency(unsigned int steps)
{
  m_latency = steps;
  m_delay.clear();
}

void vpCameraSensorModel::setSeed(unsigned int seed)
{
  m_rng.seed(seed);
  m_normal.reset();
  m_uniform.reset();
  m_burstRemaining = 0;
  m_step = 0;
  m_delay.clear();
}

vpCameraMeasurement vpCameraSensorModel::project(const vpHomogeneousMatrix &wMb, const vpColVector &p_W) const
{
  vpCameraMeasurement m;
  const vpHomogeneousMatrix cMw = (wMb * m_bMc).inverse();
  vpColVector pw(4, 1.0);
  for (unsigned int i = 0; i < 3; ++i)
    pw[i] = p_W[i];
  const vpColVector pc = cMw * pw;
  for (unsigned int i = 0; i < 3; ++i)
    m.cP[i] = pc[i];
  m.range = std::sqrt(pc[0] * pc[0] + pc[1] * pc[1] + pc[2] * pc[2]);
  if (m.range > 0.0) {
    for (unsigned int i = 0; i < 3; ++i)
      m.bearing[i] = pc[i] / m.range;
  }
  m.inFront = pc[2] > 1e-9;
  if (m.inFront) {
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(m_cam, pc[0] / pc[2], pc[1] / pc[2], ip);
    m.u = ip.get_u();
    m.v = ip.get_v();
    m.inImage = m.u >= 0.0 && m.u <= m_width && m.v >= 0.0 && m.v <= m_height;
  }
  // A point so far away that its range or pixel overflows is not a measurement.
  if (!std::isfinite(m.range) || !std::isfinite(m.u) || !std::isfinite(m.v)) {
    m.inFront = m.inImage = false;
  }
  m.valid = m.inImage;
  m.stepIndex = m_step;
  return m;
}

vpCameraMeasurement vpCameraSensorModel::measure(const vpHomogeneousMatrix &wMb, const vpColVector &p_W)
{
  if (p_W.size() != 3 || !std::isfinite(p_W[0]) || !std::isfinite(p_W[1]) || !std::isfinite(p_W[2]) ||
      !std::isfinite(wMb.getTranslationVector().sumSquare())) {
    throw vpException(vpException::badValue, "vpCameraSensorModel::measure: non-finite pose or point");
  }
  vpCameraMeasurement m = project(wMb, p_W);

  // Noise is drawn every step (even when unused) so that the random sequence does not depend on visibility.
  const double nu = m_normal(m_rng), nv = m_normal(m_rng), nr = m_normal(m_rng);
  const double draw = m_uniform(m_rng);
  if (m.inFront) {
    m.u += m_pixelNoise * nu;
    m.v += m_pixelNoise * nv;
    m.range *= std::max(1e-3, 1.0 + m_rangeNoise * nr);
    // Bearing from the (noisy) pixel, so that both stay consistent.
    double x = 0.0, y = 0.0;
    vpPixelMeterConversion::convertPoint(m_cam, m.u, m.v, x, y);
    const double nrm = std::sqrt(x * x + y * y + 1.0);
    m.bearing[0] = x / nrm;
    m.bearing[1] = y / nrm;
    m.bearing[2] = 1.0 / nrm;
    // Noise that overflows the pixel or the range leaves no usable measurement.
    if (!std::isfinite(m.u) || !std::isfinite(m.v) || !std::isfinite(m.range) || !std::isfinite(nrm))
      m.inImage = false;
  }

  // Dropout bursts: start probability chosen so that the long-run dropped fraction is m_dropoutFraction.
  if (m_burstRemaining == 0 && m_dropoutFraction > 0.0) {
    const double L = static_cast<double>(m_burst);
    const double s = m_dropoutFraction / (L * (1.0 - m_dropoutFraction) + m_dropoutFraction);
    if (draw < s)
      m_burstRemaining = m_burst;
  }
  if (m_burstRemaining > 0) {
    m.dropped = true;
    --m_burstRemaining;
  }
  m.valid = m.inImage && !m.dropped;
  ++m_step;

  if (m_latency == 0)
    return m;
  m_delay.push_back(m);
  if (m_delay.size() <= m_latency) {
    vpCameraMeasurement none; // nothing has arrived yet
    none.stepIndex = -1;
    return none;
  }
  vpCameraMeasurement out = m_delay.front();
  m_delay.pop_front();
  return out;
}
