/*
 * Internal to visp_estimation (not installed): the Eigen types of vpTargetMotionEstimator and the record of one
 * control step that its parts share.
 * GPL-2.0-or-later.
 */
#ifndef VP_TARGET_ESTIMATION_TYPES_H
#define VP_TARGET_ESTIMATION_TYPES_H

#include <Eigen/Core>

#include <visp3/estimation/vpTargetMotionEstimatorConfig.h>

namespace vpTargetEstimation {
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
// Filter state [p, v_T, a_T, j_T] (12): the relative position, the target's velocity, acceleration and jerk. The
// Singer acceleration model leaves the jerk block at zero (its rows of the transition and noise are zero).
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using Mat123 = Eigen::Matrix<double, 12, 3>;

//! Models of the IMM: the quiet one, up to kMaxManoeuvreFrequencies harmonic ones, the periodic one, the rest model.
constexpr int kMaxModels = vpTargetMotionEstimatorConfig::kMaxModels;

//! One control step: the estimate at that step (per model and combined) and the vehicle inputs recorded for it.
struct StepRecord
{
  Vec12 x = Vec12::Zero();     //!< combined (moment-matched) posterior at this step
  Mat12 P = Mat12::Zero();     //!< its covariance
  Vec12 xm[kMaxModels];        //!< per-model posteriors (IMM: 0 quiet, 1.. manoeuvring, last the rest model)
  Mat12 Pm[kMaxModels];        //!< their covariances
  double mu[kMaxModels];       //!< mode probabilities
  Vec3 vW = Vec3::Zero();      //!< vehicle velocity at this step
  Mat3 RWB = Mat3::Identity(); //!< vehicle attitude at this step
  Vec3 sW = Vec3::Zero();      //!< vehicle displacement since the first step (world axes)
  bool hasState = false;       //!< false before the filter was initialised
  StepRecord()
  {
    for (int j = 0; j < kMaxModels; ++j) {
      xm[j].setZero();
      Pm[j].setZero();
      mu[j] = j == 0 ? 1.0 : 0.0;
    }
  }
};
} // namespace vpTargetEstimation

#endif
