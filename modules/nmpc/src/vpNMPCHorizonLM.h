/*
 * Internal (not installed): the single-shooting Levenberg-Marquardt solve of the horizon with a stage-wise (Riccati)
 * linear solve, O(N) per iteration and allocation free once sized.
 *
 * The iteration is that of Ceres' TRUST_REGION minimizer with the LEVENBERG_MARQUARDT strategy, Jacobi scaling,
 * DENSE_NORMAL_CHOLESKY and the actuation bounds as box constraints (projection of every trial point and Ceres'
 * projected Armijo line search), with the same defaults and termination tests; only the linear algebra differs.
 * Ceres forms J^T J of the dense 17N x 4N horizon Jacobian (O(N^3)); here the damped Gauss-Newton step
 *
 *   min_du 1/2 |r + J du|^2 + 1/2 du^T Lambda du,   Lambda = diag(J^T J) clamped, divided by the radius,
 *
 * is solved as the equivalent linear-quadratic problem over the error states dx_k (dx_0 = 0):
 *
 *   min sum_k 1/2 |G_k dx_k + H_k du_{k-1} + r_k|^2 + 1/2 |Hu_k du_{k-1} + ru_k|^2 + 1/2 du_{k-1}^T Lambda_k du_{k-1}
 *   s.t. dx_{k+1} = A_k dx_k + B_k du_k,
 *
 * by a backward Riccati recursion (value function 1/2 dx^T P dx + p^T dx) and a forward pass, which gives the same
 * step as the normal equations in exact arithmetic. The gradient J^T r is the adjoint recursion
 * lambda_k = G_k^T r_k + A_k^T lambda_{k+1}, the column norms of J (Jacobi scaling and the LM diagonal) the
 * Lyapunov recursion L_k = G_k^T G_k + A_k^T L_{k+1} A_k, and the model decrease uses J du from the forward pass:
 * the dense Jacobian is never formed.
 */
#ifndef VP_NMPC_HORIZON_LM_INTERNAL_H
#define VP_NMPC_HORIZON_LM_INTERNAL_H

#include "vpNMPCLevenbergMarquardt.h"
#include "vpNMPCProblem.h"

#include <vector>

namespace vpNMPCInternal {
//! Levenberg-Marquardt on the single-shooting horizon of an OcpProblem with the stage-wise linear algebra (file
//! comment).
class HorizonLM : public vpNMPCLevenbergMarquardt::StagewiseLMWorkspace
{
public:
  //! Linearise at U (residuals, step and stage Jacobians, gradient, squared column norms of J). False if not finite.
  bool linearize(const OcpProblem &s, const State &x0, const double *U);
  //! After linearize(): the damped step (J^T J + diag(damping)) du = -J^T r and the model decrease
  //! -(J du)^T (r + J du / 2). False if a stage's 4x4 block is not positive definite.
  bool dampedStep(const double *damping, double *du, double &modelDecrease);
  //! Cost 1/2 |r|^2 at U, +inf if not finite.
  double cost(const OcpProblem &s, const State &x0, const double *U) const;
  //! Directional derivative of the cost at U along d (forward sensitivities, O(N)); NaN if not finite.
  double directionalDerivative(const OcpProblem &s, const State &x0, const double *U, const double *d) const;

  /*!
    Minimise the single-shooting cost of s from x0 over U (4N values, in: warm start, out: the lowest-cost iterate)
    within [s.uMin, s.uMax] per stage. Allocation free when resize(s.N) was called before.
  */
  vpNMPCLevenbergMarquardt::StagewiseLMSummary solve(const OcpProblem &s, const State &x0, double *U,
                                                     const vpNMPCLevenbergMarquardt::StagewiseLMOptions &o);
  //! Size the workspace for horizon N (the only place that allocates).
  void resize(int N);

private:
  using Mat49 = Eigen::Matrix<double, 4, 9>;
  using Mat4 = Eigen::Matrix4d;
  using Vec9 = Eigen::Matrix<double, 9, 1>;
  using Vec13 = Eigen::Matrix<double, kStateRows, 1>;
  using Vec4r = Eigen::Matrix<double, kInputRows, 1>;

  // Linearisation, per step / stage k = 0..N-1 (step k: x_k -> x_{k+1} with u_k; stage k + 1 at x_{k+1}, u_k).
  std::vector<Mat9> m_A, m_W, m_K9; // A_k; G^T G; scratch
  std::vector<Mat94> m_B;           // B_k
  std::vector<StageJacobian> m_J;   // G, H, Hu of stage k + 1
  std::vector<Mat49> m_C, m_K;      // H^T G; feedback gain of the Riccati step
  std::vector<Mat4> m_R0;           // H^T H + Hu^T Hu
  std::vector<Vec9> m_gx;           // G^T r
  std::vector<Vec4> m_gu, m_kff;    // H^T r + Hu^T ru; feed-forward of the Riccati step
  std::vector<double> m_res;        // 17N residuals
};

} // namespace vpNMPCInternal
#endif
