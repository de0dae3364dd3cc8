/*
 * Internal to visp_estimation (not installed): the bank of motion models of vpTargetMotionEstimator, built from the
 * configuration, with each model's discrete transition and process noise, and the re-centring of the harmonic models
 * on the target's estimated frequency (adaptiveFrequency).
 * GPL-2.0-or-later.
 */
#ifndef VP_TARGET_MODEL_BANK_H
#define VP_TARGET_MODEL_BANK_H

#include "vpTargetProcessModel.h"

namespace vpTargetEstimation {
/*!
  The models of the filter. Model 0 is the quiet one of the IMM (the only one without interactingModels: then it is
  the manoeuvring model), models 1 to M the manoeuvring ones (one per manoeuvreFrequencies entry for
  MOTION_MANOEUVRE_HARMONIC, else one), the last one the rest model (restModel, IMM only).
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

  //! Moves the harmonic models to \p centre times their configured ratios (their matrices recomputed); ignored when
  //! \p centre is not > 0 or is the current centre.
  void setCentreFrequency(double centre);

  /*!
    adaptiveFrequency: for a harmonic motion the acceleration is the velocity's oscillating part turned by 90 deg
    and scaled by omega, so omega^2 = E|a_T|^2 / E|v_T - E v_T|^2. Both moments are exponential averages (time
    constant frequencyTimeConstant) of the combined estimate \p x of a step; once the velocity's oscillating part
    exceeds 0.3 m/s RMS, the bank is re-centred on the estimate (clamped to [minManoeuvreFrequency,
    maxManoeuvreFrequency]) when it moved by more than 2 %. Does nothing without adaptiveFrequency or harmonic models.
  */
  void adaptFrequency(const Vec12 &x);

private:
  bool m_adaptive = false;
  double m_dt = 0.05, m_velocityNoise = 0.0;
  double m_frequencyTimeConstant = 4.0, m_minFrequency = 0.3, m_maxFrequency = 3.0;
  double m_alpha = 1.0;
  ModelSpec m_model[kMaxModels];
  Mat12 m_Phi[kMaxModels]; // transition over dt per model
  Mat12 m_Q[kMaxModels];   // process noise per model
  int m_nModels = 1;
  int m_restIndex = -1;

  // Running moments of the estimated target velocity and acceleration, the bank's centre frequency (configured and
  // now) and each harmonic model's frequency relative to it.
  Vec3 m_vMean = Vec3::Zero();
  double m_varV = 0.0, m_varA = 0.0;
  bool m_momentsStarted = false;
  double m_omegaCentre0 = 0.0, m_omegaCentre = 0.0;
  double m_omegaRatio[kMaxModels] = {};
};
} // namespace vpTargetEstimation

#endif
