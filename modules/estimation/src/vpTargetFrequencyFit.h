/*
 * Internal to visp_estimation (not installed): the frequency of the target's oscillation for vpTargetMotionEstimator,
 * a least-squares sinusoid fit of the measured target positions over a sliding window (adaptiveFrequency).
 * GPL-2.0-or-later.
 */
#ifndef VP_TARGET_FREQUENCY_FIT_H
#define VP_TARGET_FREQUENCY_FIT_H

#include <vector>

#include "vpTargetEstimationTypes.h"

namespace vpTargetEstimation {
/*!
  Maximum-likelihood frequency of an oscillating target. The samples are the measured target positions in the world
  frame (the converted measurement plus the vehicle's integrated displacement) at their control steps. Over the
  samples of the last \e frequencyWindow seconds, each world axis i is fitted by least squares with
  \f[ y_i(t) = c_i + d_i\,t + \alpha_i \cos\omega t + \beta_i \sin\omega t \f]
  (one \f$\omega\f$ for the three axes; the linear term takes a forward drift, such as the S path's, and the drift of
  the integrated vehicle velocity). For white measurement noise the \f$\omega\f$ that maximises the variance the
  sinusoid explains is the maximum-likelihood estimate (the periodogram peak, which reaches the Cramer-Rao bound at
  the signal-to-noise ratios of a tracked target). It is searched on a logarithmic grid over [minManoeuvreFrequency,
  maxManoeuvreFrequency] (above \f$\pi\f$ / the span of the samples: half a period at least) and refined by golden
  section in the best grid cell. The fit is accepted when the sinusoid explains at least minPeriodicFraction of the
  variance left by the linear fit: a target at rest, drifting or moving without a period is not given one.
  Samples are kept in a ring buffer allocated by the constructor; add() and fit() do not allocate.
*/
class FrequencyFit
{
public:
  //! Room for the samples of the window of the validated \p cfg (frequencyWindow / dt + 1). Allocates.
  explicit FrequencyFit(const vpTargetMotionEstimatorConfig &cfg);
  FrequencyFit() = default;

  //! Forgets every sample.
  void clear();
  //! Records the target position \p y (world axes) measured at the absolute control step \p step.
  void add(long long step, const Vec3 &y);
  /*!
    Fits the samples of the window that ends at the absolute step \p now. Returns true and sets \p omega [rad/s]
    when at least kMinSamples samples span more than a half period of the lowest frequency searched and the fit is
    accepted (see the class description); else false, \p omega unchanged.
  */
  bool fit(long long now, double &omega);
  //! Fraction of the variance about the linear fit that the sinusoid of the last fit() explained, in [0, 1].
  double periodicFraction() const { return m_fraction; }

  //! Fewest samples a fit needs.
  static constexpr int kMinSamples = 40;

private:
  // Variance of the selected samples about their mean that the regressors [1, t, cos wt, sin wt] explain.
  double explained(double w) const;
  // Gathers the samples of the window ending at \p now (time relative to it, means); false if too few.
  bool select(long long now);

  std::vector<long long> m_step; // ring buffer: step of each sample
  std::vector<Vec3> m_y;         // and its position
  size_t m_head = 0, m_count = 0;
  double m_dt = 0.05, m_window = 8.0, m_minFrequency = 0.3, m_maxFrequency = 3.0, m_minFraction = 0.5;
  // The selection of the current fit: times relative to now, and the means removed.
  std::vector<double> m_t;
  std::vector<Vec3> m_d;
  size_t m_n = 0;
  double m_span = 0.0, m_total = 0.0, m_fraction = 0.0;
  // The normal equations' [1, t] block of the selection (t centred on m_tc) and the variance it explains.
  double m_tc = 0.0, m_g00 = 0.0, m_g01 = 0.0, m_g11 = 0.0, m_linear = 0.0;
  Vec3 m_b0 = Vec3::Zero(), m_b1 = Vec3::Zero();
};
} // namespace vpTargetEstimation

#endif
