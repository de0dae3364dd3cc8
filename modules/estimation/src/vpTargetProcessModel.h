/*
 * Internal to visp_estimation (not installed): the process models of vpTargetMotionEstimator per world axis (Singer
 * acceleration, Singer jerk, harmonic acceleration, rest) and their exact discretisation, transition Phi and process
 * noise Q.
 * GPL-2.0-or-later.
 */
#ifndef VP_TARGET_PROCESS_MODEL_H
#define VP_TARGET_PROCESS_MODEL_H

#include "vpTargetEstimationTypes.h"

namespace vpTargetEstimation {
//! (1 - e^{-a t}) / a, accurate for any a t >= 0.
double singerC1(double alpha, double t);
//! (a t - 1 + e^{-a t}) / a^2, accurate for any a t >= 0 (series where the closed form cancels).
double singerC2(double alpha, double t);

//! One motion model of the filter, per axis.
struct ModelSpec
{
  enum Kind
  {
    ACCELERATION, //!< Singer acceleration: [p, v, a], a' = -alpha a + w
    JERK,         //!< Singer jerk: [p, v, a, j], j' = -alpha j + w
    HARMONIC,     //!< harmonic acceleration: [p, v, a, j], a'' = -omega^2 a + w (undamped)
    REST          //!< target at rest: [p], p' = w (a random walk of density sigma^2), v = a = j = 0
  };
  Kind kind = ACCELERATION;
  double sigma = 0.0;      //!< white noise density 2 sigma^2 alpha on the driven state (a or j); REST: sigma^2 on p
  double omega = 0.0;      //!< HARMONIC only [rad/s]
  bool manoeuvring = true; //!< counted by getManoeuvreProbability() (false: the quiet and rest models of an IMM)
  bool hasJerk() const { return kind == JERK || kind == HARMONIC; }
};

//! Per-axis generator A of model \p m on [p, v, a, j] (without the input). The jerk row and column of the
//! acceleration model are zero; the rest model is not a linear generator and is handled by the functions below.
Mat4 perAxisGenerator(const ModelSpec &m, double alpha);

//! Per-axis transition exp(A T); the acceleration model's entries in closed form (the jerk block is the identity
//! there, the state is held at zero by its zero covariance and zero initial value); the rest model keeps p only.
Mat4 perAxisTransition(const ModelSpec &m, double alpha, double T);

/*!
  Per-axis process noise over T by Van Loan's method: with C = [[-A, G q G^T], [0, A^T]] h,
  expm(C) = [[., Phi^{-1} Q], [0, Phi^T]]. The -A block grows as e^{alpha h}, so it is evaluated on h = T / 2^k with
  alpha h <= 0.5 and doubled exactly k times: Q(2h) = Phi(h) Q(h) Phi(h)^T + Q(h), Phi(2h) = Phi(h)^2. The white
  noise drives the last state of the model (a or j) with spectral density 2 sigma^2 alpha, so that this state's
  stationary std is sigma (Singer models; the undamped harmonic model has no stationary jerk, the density is the
  same). The harmonic model's generator grows as omega, so h also satisfies omega h <= 0.5. Rest model: sigma^2 T on
  the position.
*/
Mat4 perAxisProcessNoise(const ModelSpec &m, double alpha, double T);

//! Kronecker product B (x) I_3, i.e. the per-axis matrix applied to the blocks [p, v_T, a_T, j_T].
Mat12 perAxis(const Mat4 &B);

//! Transition \p F and process noise \p Q of model \p m over one step \p dt, with the noise of the vehicle-velocity
//! input (std \p velocityNoise per axis) added to the position block: velocityNoise^2 dt^2 I_3.
void modelMatrices(const ModelSpec &m, double alpha, double dt, double velocityNoise, Mat12 &F, Mat12 &Q);
} // namespace vpTargetEstimation

#endif
