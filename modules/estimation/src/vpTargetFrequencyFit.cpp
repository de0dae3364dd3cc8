#include "vpTargetFrequencyFit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace vpTargetEstimation {
namespace {
constexpr int kGridPoints = 40;         // logarithmic grid over the searched band
constexpr int kGoldenSteps = 14;        // golden-section steps in the best grid cell (its width shrinks by 0.618 each)
constexpr double kTinyVariance = 1e-12; // below it the samples do not move: no fit
} // namespace

FrequencyFit::FrequencyFit(const vpTargetMotionEstimatorConfig &cfg)
    : m_dt(cfg.dt), m_window(cfg.frequencyWindow), m_minFrequency(cfg.minManoeuvreFrequency),
      m_maxFrequency(cfg.maxManoeuvreFrequency), m_minFraction(cfg.minPeriodicFraction)
{
  const size_t n = static_cast<size_t>(std::ceil(cfg.frequencyWindow / cfg.dt)) + 1;
  m_step.assign(n, 0);
  m_y.assign(n, Vec3::Zero());
  m_t.assign(n, 0.0);
  m_d.assign(n, Vec3::Zero());
}

void FrequencyFit::clear()
{
  m_head = m_count = m_n = 0;
  m_fraction = 0.0;
}

void FrequencyFit::add(long long step, const Vec3 &y)
{
  if (m_step.empty())
    return;
  m_step[m_head] = step;
  m_y[m_head] = y;
  m_head = (m_head + 1) % m_step.size();
  m_count = std::min(m_count + 1, m_step.size());
}

bool FrequencyFit::select(long long now)
{
  const size_t cap = m_step.size();
  const long long oldest = now - static_cast<long long>(std::floor(m_window / m_dt + 1e-9));
  m_n = 0;
  Vec3 mean = Vec3::Zero();
  double tMin = 0.0;
  for (size_t k = 0; k < m_count; ++k) { // oldest first: the samples arrive in step order
    const size_t i = (m_head + cap - m_count + k) % cap;
    if (m_step[i] < oldest || m_step[i] > now)
      continue;
    m_t[m_n] = static_cast<double>(m_step[i] - now) * m_dt;
    m_d[m_n] = m_y[i];
    mean += m_y[i];
    tMin = std::min(tMin, m_t[m_n]);
    ++m_n;
  }
  if (m_n < static_cast<size_t>(kMinSamples))
    return false;
  mean /= static_cast<double>(m_n);
  m_total = 0.0;
  for (size_t i = 0; i < m_n; ++i) {
    m_d[i] -= mean;
    m_total += m_d[i].squaredNorm();
  }
  m_span = -tMin;
  m_tc = -0.5 * m_span; // the linear regressor centred on the window
  m_g00 = static_cast<double>(m_n);
  m_g01 = m_g11 = 0.0;
  m_b0.setZero();
  m_b1.setZero();
  for (size_t i = 0; i < m_n; ++i) {
    const double tau = m_t[i] - m_tc;
    m_g01 += tau;
    m_g11 += tau * tau;
    m_b0 += m_d[i];
    m_b1 += tau * m_d[i];
  }
  Eigen::Matrix2d G2;
  G2 << m_g00, m_g01, m_g01, m_g11;
  Eigen::Matrix<double, 2, 3> B2;
  B2.row(0) = m_b0.transpose();
  B2.row(1) = m_b1.transpose();
  m_linear = (B2.transpose() * G2.ldlt().solve(B2)).trace();
  return m_total > kTinyVariance;
}

double FrequencyFit::explained(double w) const
{
  // The sums of the normal equations that depend on w (the [1, t] block is the selection's); per sample 15
  // multiply-adds, cos / sin of w t by rotation from sample to sample (the samples lie on the control steps).
  double sc = 0, ss = 0, stc = 0, sts = 0, scc = 0, sss = 0, scs = 0;
  Vec3 bc = Vec3::Zero(), bs = Vec3::Zero();
  double c = std::cos(w * m_t[0]), s = std::sin(w * m_t[0]);
  const double c1 = std::cos(w * m_dt), s1 = std::sin(w * m_dt);
  for (size_t i = 0; i < m_n; ++i) {
    if (i > 0) {
      const double gap = m_t[i] - m_t[i - 1];
      double cg = c1, sg = s1;
      if (std::fabs(gap - m_dt) > 1e-9 * m_dt) {
        cg = std::cos(w * gap);
        sg = std::sin(w * gap);
      }
      const double cn = c * cg - s * sg;
      s = s * cg + c * sg;
      c = cn;
    }
    const double tau = m_t[i] - m_tc;
    sc += c;
    ss += s;
    stc += tau * c;
    sts += tau * s;
    scc += c * c;
    sss += s * s;
    scs += c * s;
    bc += c * m_d[i];
    bs += s * m_d[i];
  }
  Eigen::Matrix4d G;
  G << m_g00, m_g01, sc, ss, m_g01, m_g11, stc, sts, sc, stc, scc, scs, ss, sts, scs, sss;
  Eigen::Matrix<double, 4, 3> B;
  B.row(0) = m_b0.transpose();
  B.row(1) = m_b1.transpose();
  B.row(2) = bc.transpose();
  B.row(3) = bs.transpose();
  return (B.transpose() * G.ldlt().solve(B)).trace();
}

bool FrequencyFit::fit(long long now, double &omega)
{
  m_fraction = 0.0;
  if (!select(now))
    return false;
  const double lo = std::max(m_minFrequency, M_PI / std::max(m_span, m_dt)), hi = m_maxFrequency;
  if (!(lo < hi))
    return false;
  const double ratio = std::pow(hi / lo, 1.0 / (kGridPoints - 1));
  double best = -1.0, bestW = lo;
  for (int g = 0; g < kGridPoints; ++g) {
    const double w = lo * std::pow(ratio, g);
    const double e = explained(w);
    if (e > best) {
      best = e;
      bestW = w;
    }
  }
  // Golden section on log(w) over the grid cells on either side of the best point.
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = std::log(std::max(lo, bestW / ratio)), b = std::log(std::min(hi, bestW * ratio));
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
  double f1 = explained(std::exp(x1)), f2 = explained(std::exp(x2));
  for (int k = 0; k < kGoldenSteps; ++k) {
    if (f1 > f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - phi * (b - a);
      f1 = explained(std::exp(x1));
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + phi * (b - a);
      f2 = explained(std::exp(x2));
    }
  }
  double w = std::exp(0.5 * (a + b));
  double e = explained(w);
  if (best > e) { // the grid point beats the refinement (a flat or rounded peak)
    w = bestW;
    e = explained(w);
  }
  const double left = m_total - m_linear; // variance about the linear fit
  m_fraction = left > kTinyVariance ? std::min(1.0, std::max(0.0, (e - m_linear) / left)) : 0.0;
  if (m_fraction < m_minFraction)
    return false;
  omega = w;
  return true;
}
} // namespace vpTargetEstimation
