/*
 * Internal to visp_estimation (not installed): the bank of motion models of vpTargetMotionEstimator, built from the
 * configuration, with each model's discrete transition and process noise, and the re-centring of the harmonic models
 * on the target's fitted frequency (adaptiveFrequency).
 * GPL-2.0-or-later.
 */
#ifndef VP_TARGET_MODEL_BANK_H
#define VP_TARGET_MODEL_BANK_H

#include "vpTargetProcessModel.h"

namespace vpTargetEstimation {
/*!
  The models of the filter. Model 0 is the quiet one of the IMM (the only one without interactingModels: then it is
  the manoeuvring model), models 1 to M the manoeuvring ones (one per manoeuvreFrequencies entry for
  MOTION_MANOEUVRE_HARMONIC, then, with adaptiveFrequency, the periodic model at the centre frequency with
  sigmaJerkPeriodic; else one), the last one the rest model (restModel, IMM only).
*/
class ModelBank
{
public:
  /*!
    Builds the bank of the validated configuration \p cfg; the frequency estimate starts over (as reset()). Nothing
    allocates.
  */
  void configure(const vpTargetMotionEstimatorConfig &cfg);
  //! Forgets the frequency estimate and moves the harmonic models back to their configured frequencies.
  void reset();

  int size() const { return m_nModels; }
  const ModelSpec &model(int j) const { return m_model[j]; }
  const Mat12 &transition(int j) const { return m_Phi[j]; }
  const Mat12 &processNoise(int j) const { return m_Q[j]; }
  //! 1 / tau.
  double alpha() const { return m_alpha; }
  //! Index of the rest model, -1 without it.
  int restIndex() const { return m_restIndex; }
  //! Number of manoeuvring models.
  int manoeuvringCount() const;
  //! True if a model carries the jerk (Singer jerk or harmonic).
  bool anyJerk() const;
  //! Centre frequency of the harmonic models now [rad/s] (the geometric mean of their frequencies); 0 without any.
  double centreFrequency() const { return m_omegaCentre; }

  //! True when the harmonic models follow the target's frequency (adaptiveFrequency with harmonic models).
  bool adaptive() const { return m_adaptive && m_omegaCentre0 > 0.0; }
  /*!
    Moves the harmonic models to \p centre, clamped to [minManoeuvreFrequency, maxManoeuvreFrequency], times their
    ratios to the configured centre (the periodic model: 1), their matrices recomputed; ignored when \p centre is
    not > 0 or the clamped value is the current centre.
  */
  void setCentreFrequency(double centre);
  //! setCentreFrequency() with the frequency a fit accepted: from then on (until reset()) the periodic model admits().
  void setFittedFrequency(double omega);
  //! Index of the periodic model, -1 without it.
  int periodicIndex() const { return m_periodicIndex; }
  /*!
    False for the periodic model until a fitted frequency was set (setFittedFrequency()): a model so stiff, at a
    frequency no fit has found, would take the probability of a target at rest by explaining its noise as a slow
    oscillation. True for every other model.
  */
  bool admits(int j) const { return j != m_periodicIndex || m_fitted; }

private:
  // Moves the harmonic models to \p centre (> 0, not clamped) times their ratios.
  void applyCentre(double centre);

  bool m_adaptive = false;
  double m_dt = 0.05, m_velocityNoise = 0.0;
  double m_minFrequency = 0.3, m_maxFrequency = 3.0;
  double m_alpha = 1.0;
  ModelSpec m_model[kMaxModels];
  Mat12 m_Phi[kMaxModels]; // transition over dt per model
  Mat12 m_Q[kMaxModels];   // process noise per model
  int m_nModels = 1;
  int m_restIndex = -1;
  int m_periodicIndex = -1;
  bool m_fitted = false;

  // The bank's centre frequency (configured and now) and each harmonic model's frequency relative to it.
  double m_omegaCentre0 = 0.0, m_omegaCentre = 0.0;
  double m_omegaRatio[kMaxModels] = {};
};
} // namespace vpTargetEstimation

#endif
