/*
 * Internal to visp_estimation (not installed): the measurement model of vpTargetMotionEstimator, a bearing and a
 * range of the camera converted to the target's position relative to the vehicle, its covariance, the innovation test
 * (NIS) and the Kalman update of each model.
 * GPL-2.0-or-later.
 */
#ifndef VP_TARGET_BEARING_RANGE_MEASUREMENT_H
#define VP_TARGET_BEARING_RANGE_MEASUREMENT_H

#include <Eigen/Cholesky>

#include "vpTargetModelBank.h"

namespace vpTargetEstimation {
/*!
  Converted measurement z = R_WB (R_BC n r + p_BC) of the bearing n (unit, camera frame) and range r, H = [I 0 0 0].
  Its covariance is evaluated at the measured bearing and at a range rho (the predicted one once initialised): a
  covariance scaled by the measured range gives short readings more weight, which biases the estimate towards the
  camera (by about 2 % of the range at 20 m and 8.8 % range noise). The residual correlation of the covariance with
  the bearing error is removed to first order by bearingCorrelationCorrection().
*/
class BearingRangeMeasurement
{
public:
  //! Camera extrinsics and noise of the validated \p cfg.
  void configure(const vpTargetMotionEstimatorConfig &cfg);

  //! Camera-to-world rotation R_WB R_BC.
  Mat3 cameraToWorld(const Mat3 &RWB) const { return RWB * m_RBC; }
  //! Converted measurement (world axes, relative to the body origin).
  Vec3 position(const Mat3 &RWB, const Vec3 &n, double r) const { return RWB * (m_RBC * (n * r) + m_pBC); }
  //! Range from the camera of the relative position \p p (world axes) seen with attitude \p RWB.
  double range(const Mat3 &RWB, const Vec3 &p) const
  {
    return (m_RBC.transpose() * (RWB.transpose() * p - m_pBC)).norm();
  }

  /*!
    Camera-frame covariance of the converted measurement r n for the bearing \p n and range \p rho:
    rho^2 n_z^2 (I - nn^T) D (I - nn^T) + (sigma_r rho)^2 nn^T, D = diag(sigma_x^2, sigma_y^2, 0).
    With \p dm >= 0, instead its derivative with respect to the normalised image coordinate dm (0: x, 1: y), the
    bearing moving by dn = n_z (I - nn^T) e_dm.
  */
  Mat3 cameraCovariance(const Vec3 &n, double rho, int dm = -1) const;
  //! World covariance R_WC Rc R_WC^T, symmetrised, with a numerical floor of (1e-6 m)^2.
  Mat3 worldCovariance(const Mat3 &RWC, const Vec3 &n, double rho) const;

  /*!
    First-order correction of the bias that comes from evaluating R at the measured bearing: the bearing error
    dm (normalised image coordinates, covariance D) tilts the long radial axis of R and moves the converted point
    tangentially by rho n_z (I - nn^T) dm, so the gain K(dm) is correlated with the error it multiplies. To first
    order, E[K(dm) (z - p)] = sum_j dK/dm_j E[dm_j (z - p)] with dK/dm_j = -K (dR/dm_j) S^-1 and
    E[dm_j (z - p)] = rho sigma_j^2 J_j, J_j = n_z (I - nn^T) e_j; the posterior mean is shifted by minus that
    (without it, the spurious range information of the tilted axis pulls the estimate towards the camera by about
    2 sigma_r^2 (1 - K_tangential) of the range). \p llt factorises S.
  */
  Vec12 bearingCorrelationCorrection(const Mat3 &RWC, const Vec3 &n, double rho, const Mat123 &K,
                                     const Eigen::LLT<Mat3> &llt) const;

  /*!
    Factorises the innovation covariance S = P_pp + Rw (symmetrised) of a state covariance \p P into \p llt.
    \return false if S is not positive definite.
  */
  static bool factorInnovation(const Mat12 &P, const Mat3 &Rw, Eigen::LLT<Mat3> &llt);

  //! The innovations of the models of a step for one converted measurement: factorised S_j and NIS y_j^T S_j^-1 y_j,
  //! computed once for the gate and the update.
  struct ModelInnovations
  {
    int n = 0;
    Eigen::LLT<Mat3> llt[kMaxModels];
    double nis[kMaxModels] = {};
    //! Smallest NIS over the models: the measurement lies inside the union of their gates when it is below the gate.
    double smallestNIS() const;
  };

  /*!
    The innovations of the \p n models of \p e for the converted measurement \p z (covariance \p Rw), into \p out.
    \return false if an innovation covariance is not positive definite.
  */
  static bool modelInnovations(int n, const Vec3 &z, const Mat3 &Rw, const StepRecord &e, ModelInnovations &out);

  /*!
    Kalman update of the models of \p e with the converted measurement \p z (covariance \p Rw, evaluated once at the
    combined prediction; bearing \p n, range \p rho, camera-to-world \p RWC for the correction), their innovations
    \p in from modelInnovations() on the same \p e, \p z, \p Rw. Per model: K = P H^T S^-1, Joseph form, and the
    log-likelihood -y^T S^-1 y / 2 - log det(S) / 2 (up to a constant common to the models) into \p logLik.
  */
  void updateModels(const ModelInnovations &in, const Vec3 &z, const Mat3 &Rw, const Mat3 &RWC, const Vec3 &bearing,
                    double rho, StepRecord &e, double *logLik) const;

private:
  Mat3 m_RBC = Mat3::Identity();
  Vec3 m_pBC = Vec3::Zero();
  double m_sigmaX = 0.0, m_sigmaY = 0.0, m_rangeNoise = 0.0;
};
} // namespace vpTargetEstimation

#endif
