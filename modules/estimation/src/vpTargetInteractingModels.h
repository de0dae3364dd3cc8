/*
 * Internal to visp_estimation (not installed): the Interacting Multiple Model part of vpTargetMotionEstimator, the
 * Markov table of the mode switches, the mixing and per-model prediction, the combination of the models and the
 * update of the mode probabilities from the models' measurement likelihoods.
 * GPL-2.0-or-later.
 */
#ifndef VP_TARGET_INTERACTING_MODELS_H
#define VP_TARGET_INTERACTING_MODELS_H

#include "vpTargetModelBank.h"

namespace vpTargetEstimation {
class InteractingModels
{
public:
  //! Prior probability of the manoeuvring models together (shared equally) at initialisation and re-initialisation.
  static constexpr double priorManoeuvre = 0.5;

  /*!
    Markov table of \p bank's models for the validated \p cfg. Per step, a model switches to each other model with
    probability p / (n - 1), p = 1 - exp(-modeSwitchRate dt), n the number of models other than the rest model; into
    the rest model with 1 - exp(-restEntryRate dt); the rest model switches out to each other model with p / n.
  */
  void configure(const vpTargetMotionEstimatorConfig &cfg, const ModelBank &bank);
  //! Probability of the switch from model \p i to model \p j in one step.
  double transitionProbability(int i, int j) const { return m_Pi[i][j]; }

  /*!
    Mode probabilities at (re-)initialisation: the manoeuvring models the bank admits share priorManoeuvre, the
    quiet model has the rest; the rest model starts at 0: it has to be earned, at restEntryRate (a far target hides
    its motion in the range noise and would look at rest); a model the bank does not admit (the periodic model before
    a fitted frequency) has 0. One model: probability 1.
  */
  static void initialProbabilities(const ModelBank &bank, double *mu);

  /*!
    Prediction from \p from to \p to (the next step), the vehicle's displacement \p u taken out of the position.
    IMM: mixing first (model j starts from the mixture of the models weighted by mu_{i|j} = Pi_ij mu_i / c_j,
    c_j = sum_i Pi_ij mu_i, 0 for a model the bank does not admit), then each model's prediction; the predicted mode
    probabilities are c. Then combine().
  */
  void predict(const ModelBank &bank, const StepRecord &from, const Vec3 &u, StepRecord &to) const;

  //! Combined estimate of \p e: mean and covariance of the mixture of its \p n models (a copy with one model).
  static void combine(int n, StepRecord &e);

  /*!
    Posterior mode probabilities mu_j <- mu_j exp(logLik_j) / sum_i mu_i exp(logLik_i) of \p n models, with the
    log-likelihoods shifted by their maximum so that the exponentials do not underflow; unchanged if every weight
    is 0. One model: unchanged.
  */
  static void updateProbabilities(int n, const double *logLik, double *mu);

private:
  double m_Pi[kMaxModels][kMaxModels] = {}; // Markov transition probabilities per step, from model i to model j
};
} // namespace vpTargetEstimation

#endif
