#include "vpTargetModelBank.h"

#include <algorithm>
#include <cmath>

namespace vpTargetEstimation {
void ModelBank::configure(const vpTargetMotionEstimatorConfig &cfg)
{
  const double a = 1.0 / cfg.tau;
  const bool harmonic = cfg.motionModel == vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  const int nManoeuvre = harmonic ? static_cast<int>(cfg.manoeuvreFrequencies.size()) : 1;
  const bool rest = cfg.interactingModels && cfg.restModel;
  const int nm = cfg.interactingModels ? 1 + nManoeuvre + (rest ? 1 : 0) : 1;
  for (int j = 0; j < kMaxModels; ++j) {
    ModelSpec m;
    if (j < nm) {
      m.manoeuvring = nm == 1 || (j >= 1 && j <= nManoeuvre);
      if (rest && j == nm - 1) {
        m.kind = ModelSpec::REST;
        m.sigma = cfg.sigmaDriftRest;
      } else if (harmonic && m.manoeuvring) {
        m.kind = ModelSpec::HARMONIC;
        m.omega = cfg.manoeuvreFrequencies[static_cast<size_t>(nm == 1 ? 0 : j - 1)];
        m.sigma = cfg.sigmaJerkHarmonic;
      } else if (cfg.motionModel == vpTargetMotionEstimatorConfig::MOTION_SINGER_JERK ||
                 (cfg.motionModel == vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_JERK && m.manoeuvring)) {
        m.kind = ModelSpec::JERK;
        m.sigma = m.manoeuvring ? cfg.sigmaJerk : cfg.sigmaJerkQuiet;
      } else {
        m.kind = ModelSpec::ACCELERATION;
        m.sigma = m.manoeuvring ? cfg.sigmaAcceleration : cfg.sigmaAccelerationQuiet;
      }
      modelMatrices(m, a, cfg.dt, cfg.velocityNoise, m_Phi[j], m_Q[j]);
    } else {
      m_Phi[j].setIdentity();
      m_Q[j].setZero();
    }
    m_model[j] = m;
  }
  // The bank's centre: the geometric mean of the harmonic models' frequencies.
  double logSum = 0.0;
  int nHarmonic = 0;
  for (int j = 0; j < nm; ++j)
    if (m_model[j].kind == ModelSpec::HARMONIC) {
      logSum += std::log(std::max(m_model[j].omega, 1e-6));
      ++nHarmonic;
    }
  const double centre = nHarmonic > 0 ? std::exp(logSum / nHarmonic) : 0.0;
  m_adaptive = cfg.adaptiveFrequency;
  m_dt = cfg.dt;
  m_velocityNoise = cfg.velocityNoise;
  m_frequencyTimeConstant = cfg.frequencyTimeConstant;
  m_minFrequency = cfg.minManoeuvreFrequency;
  m_maxFrequency = cfg.maxManoeuvreFrequency;
  m_alpha = a;
  m_nModels = nm;
  m_restIndex = rest ? nm - 1 : -1;
  m_omegaCentre0 = centre;
  for (int j = 0; j < kMaxModels; ++j)
    m_omegaRatio[j] =
        (j < nm && m_model[j].kind == ModelSpec::HARMONIC && centre > 0.0) ? m_model[j].omega / centre : 0.0;
  reset();
}

void ModelBank::reset()
{
  m_vMean.setZero();
  m_varV = m_varA = 0.0;
  m_momentsStarted = false;
  m_omegaCentre = 0.0; // 0 without harmonic models, else back to where the bank was configured
  setCentreFrequency(m_omegaCentre0);
}

int ModelBank::manoeuvringCount() const
{
  int n = 0;
  for (int j = 0; j < m_nModels; ++j)
    n += m_model[j].manoeuvring ? 1 : 0;
  return n;
}

bool ModelBank::anyJerk() const
{
  bool any = false;
  for (int j = 0; j < m_nModels; ++j)
    any = any || m_model[j].hasJerk();
  return any;
}

void ModelBank::setCentreFrequency(double centre)
{
  if (!(centre > 0.0) || centre == m_omegaCentre)
    return;
  m_omegaCentre = centre;
  for (int j = 0; j < m_nModels; ++j)
    if (m_model[j].kind == ModelSpec::HARMONIC) {
      m_model[j].omega = centre * m_omegaRatio[j];
      modelMatrices(m_model[j], m_alpha, m_dt, m_velocityNoise, m_Phi[j], m_Q[j]);
    }
}

void ModelBank::adaptFrequency(const Vec12 &x)
{
  if (!m_adaptive || m_omegaCentre0 <= 0.0)
    return;
  const Vec3 v = x.segment<3>(3), acc = x.segment<3>(6);
  if (!m_momentsStarted) {
    m_vMean = v;
    m_momentsStarted = true;
    return;
  }
  const double k = std::min(1.0, m_dt / m_frequencyTimeConstant);
  m_vMean += k * (v - m_vMean);
  m_varV += k * ((v - m_vMean).squaredNorm() - m_varV);
  m_varA += k * (acc.squaredNorm() - m_varA);
  if (m_varV < 0.09)
    return;
  const double w = std::min(std::max(std::sqrt(m_varA / m_varV), m_minFrequency), m_maxFrequency);
  if (std::fabs(std::log(w / m_omegaCentre)) > 0.02)
    setCentreFrequency(w);
}
} // namespace vpTargetEstimation
