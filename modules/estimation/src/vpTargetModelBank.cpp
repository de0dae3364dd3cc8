#include "vpTargetModelBank.h"

#include <algorithm>
#include <cmath>

namespace vpTargetEstimation {
void ModelBank::configure(const vpTargetMotionEstimatorConfig &cfg)
{
  const double a = 1.0 / cfg.tau;
  const bool harmonic = cfg.motionModel == vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  const int nHarmonic = harmonic ? static_cast<int>(cfg.manoeuvreFrequencies.size()) : 0;
  const bool periodic = harmonic && cfg.adaptiveFrequency && cfg.interactingModels;
  const int nManoeuvre = harmonic ? nHarmonic + (periodic ? 1 : 0) : 1;
  const bool rest = cfg.interactingModels && cfg.restModel;
  const int nm = cfg.interactingModels ? 1 + nManoeuvre + (rest ? 1 : 0) : 1;
  double logSum = 0.0; // the bank's centre: the geometric mean of manoeuvreFrequencies
  for (int j = 0; j < nHarmonic; ++j)
    logSum += std::log(std::max(cfg.manoeuvreFrequencies[static_cast<size_t>(j)], 1e-6));
  const double centre = nHarmonic > 0 ? std::exp(logSum / nHarmonic) : 0.0;
  for (int j = 0; j < kMaxModels; ++j) {
    ModelSpec m;
    m_omegaRatio[j] = 0.0;
    if (j < nm) {
      m.manoeuvring = nm == 1 || (j >= 1 && j <= nManoeuvre);
      if (rest && j == nm - 1) {
        m.kind = ModelSpec::REST;
        m.sigma = cfg.sigmaDriftRest;
      } else if (harmonic && m.manoeuvring) {
        const bool isPeriodic = periodic && j == nManoeuvre; // the last manoeuvring model, at the centre
        m.kind = ModelSpec::HARMONIC;
        m.omega = isPeriodic ? centre : cfg.manoeuvreFrequencies[static_cast<size_t>(nm == 1 ? 0 : j - 1)];
        m.sigma = isPeriodic ? cfg.sigmaJerkPeriodic : cfg.sigmaJerkHarmonic;
        m_omegaRatio[j] = centre > 0.0 ? m.omega / centre : 0.0;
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
  m_adaptive = cfg.adaptiveFrequency && harmonic;
  m_dt = cfg.dt;
  m_velocityNoise = cfg.velocityNoise;
  m_minFrequency = cfg.minManoeuvreFrequency;
  m_maxFrequency = cfg.maxManoeuvreFrequency;
  m_alpha = a;
  m_nModels = nm;
  m_restIndex = rest ? nm - 1 : -1;
  m_periodicIndex = periodic ? nManoeuvre : -1;
  m_omegaCentre0 = centre;
  reset();
}

void ModelBank::reset()
{
  m_omegaCentre = 0.0; // 0 without harmonic models, else back to where the bank was configured
  m_fitted = false;
  applyCentre(m_omegaCentre0);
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
  if (centre > 0.0)
    applyCentre(std::min(std::max(centre, m_minFrequency), m_maxFrequency));
}

void ModelBank::setFittedFrequency(double omega)
{
  if (!(omega > 0.0))
    return;
  setCentreFrequency(omega);
  m_fitted = true;
}

void ModelBank::applyCentre(double centre)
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
} // namespace vpTargetEstimation
