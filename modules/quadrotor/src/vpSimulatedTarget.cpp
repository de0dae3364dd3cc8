#include <visp3/quadrotor/vpSimulatedTarget.h>

#include <cmath>

#include <visp3/core/vpException.h>

namespace {
void checkPoint(const vpColVector &p)
{
  if (p.size() != 3 || !std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    throw vpException(vpException::badValue, "vpSimulatedTarget: start point must be a finite 3-vector");
}

// Smoothstep ramp sigma(t) over [0, T], its derivative and its integral from 0.
void ramp(double t, double T, double &s, double &ds, double &is)
{
  if (T <= 0.0 || t >= T) {
    s = 1.0;
    ds = 0.0;
    is = (T <= 0.0) ? t : 0.5 * T + (t - T);
    return;
  }
  if (t <= 0.0) {
    s = ds = is = 0.0;
    return;
  }
  const double x = t / T;
  s = 3 * x * x - 2 * x * x * x;
  ds = (6 * x - 6 * x * x) / T;
  is = T * (x * x * x - 0.5 * x * x * x * x);
}
} // namespace

vpSimulatedTarget::vpSimulatedTarget()
    : m_motion(STATIONARY), m_p0{0, 0, 0}, m_speed(0.0), m_amplitude(0.0), m_period(1.0),
      m_ramp(0.0), m_heading{1.0, 0.0}
{
}

vpSimulatedTarget vpSimulatedTarget::stationary(const vpColVector &p0)
{
  checkPoint(p0);
  vpSimulatedTarget t;
  for (int i = 0; i < 3; ++i)
    t.m_p0[i] = p0[i];
  return t;
}

vpSimulatedTarget vpSimulatedTarget::moving(const vpColVector &p0, Motion motion, double speed, double amplitude,
                                            double period, double rampTime)
{
  vpSimulatedTarget t = stationary(p0);
  t.m_motion = motion;
  t.m_speed = speed;
  t.m_amplitude = amplitude;
  t.m_period = period;
  t.m_ramp = rampTime;
  return t;
}

vpSimulatedTarget vpSimulatedTarget::sPath(const vpColVector &p0, double speed, double amplitude, double period,
                                           double rampTime)
{
  checkPoint(p0);
  if (!std::isfinite(speed) || !std::isfinite(amplitude) || !std::isfinite(period) || period <= 0.0 ||
      !std::isfinite(rampTime) || rampTime < 0.0)
    throw vpException(vpException::badValue, "vpSimulatedTarget::sPath: invalid speed, amplitude, period or ramp");
  return moving(p0, S_PATH, speed, amplitude, period, rampTime);
}

vpSimulatedTarget vpSimulatedTarget::gate(const vpColVector &p0, double amplitude, double peakSpeed, double rampTime,
                                          double headingRad)
{
  checkPoint(p0);
  if (!std::isfinite(amplitude) || amplitude <= 0.0 || !std::isfinite(peakSpeed) || peakSpeed < 0.0 ||
      !std::isfinite(rampTime) || rampTime < 0.0 || !std::isfinite(headingRad))
    throw vpException(vpException::badValue, "vpSimulatedTarget::gate: invalid amplitude, peak speed, ramp or heading");
  vpSimulatedTarget t = moving(p0, GATE, peakSpeed, amplitude, 1.0, rampTime);
  t.m_heading[0] = std::cos(headingRad);
  t.m_heading[1] = std::sin(headingRad);
  return t;
}

vpColVector vpSimulatedTarget::position(double t) const
{
  vpColVector p(3);
  for (unsigned int i = 0; i < 3; ++i)
    p[i] = m_p0[i];
  double s, ds, is;
  ramp(t, m_ramp, s, ds, is);
  if (m_motion == S_PATH) {
    const double w = 2.0 * M_PI / m_period;
    p[0] += m_speed * is;
    p[1] += m_amplitude * s * std::sin(w * t);
  } else if (m_motion == GATE) {
    const double w = m_speed / m_amplitude, d = m_amplitude * s * std::sin(w * t);
    p[0] += d * m_heading[0];
    p[1] += d * m_heading[1];
  }
  return p;
}

vpColVector vpSimulatedTarget::velocity(double t) const
{
  vpColVector v(3, 0.0);
  double s, ds, is;
  ramp(t, m_ramp, s, ds, is);
  if (m_motion == S_PATH) {
    const double w = 2.0 * M_PI / m_period;
    v[0] = m_speed * s;
    v[1] = m_amplitude * (ds * std::sin(w * t) + s * w * std::cos(w * t));
  } else if (m_motion == GATE) {
    const double w = m_speed / m_amplitude, dd = m_amplitude * (ds * std::sin(w * t) + s * w * std::cos(w * t));
    v[0] = dd * m_heading[0];
    v[1] = dd * m_heading[1];
  }
  return v;
}
