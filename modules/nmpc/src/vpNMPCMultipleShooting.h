/*
 * Internal (not installed): the multiple-shooting form of vpServoNMPC's optimal control problem, one Ceres residual
 * block per stage. The states x_1..x_N are decision variables next to the controls, and the dynamics enter as
 * heavily weighted continuity residuals, so every residual block touches only (x_{k-1}, u_{k-1}, x_k): the Jacobian
 * is block banded and Ceres' sparse Cholesky solves each Gauss-Newton step in O(N) instead of the O(N^3) of forming
 * the dense normal equations of single shooting.
 */
#ifndef VP_NMPC_MULTIPLE_SHOOTING_INTERNAL_H
#define VP_NMPC_MULTIPLE_SHOOTING_INTERNAL_H

#include "vpNMPCOcp.h"

namespace vpNMPCInternal {
//! Rows of one multiple-shooting block: the single-shooting stage rows, then the 9 continuity (defect) rows.
constexpr int kDefectRows = 9;
constexpr int kShootingRows = kStageRows + kDefectRows;

/*!
  Stage k (1..N) of the multiple-shooting problem. The state x_j is parametrised as xbar_j [+] d_j around a nominal
  xbar_j that stays fixed during one Solve() (so Ceres sees plain Euclidean 9-vectors d_j); x_0 is the measurement.
  Residuals: the kStateRows state-term rows at x_k and the kInputRows input-term rows of u_{k-1} (evaluateStage(),
  exactly those of single shooting), then
  sqrt-weighted continuity rows  w (x_k [-] f(x_{k-1}, u_{k-1})) = w (v_k - f_v, Log(f_R^T R_k), rho_k - f_rho).
  Parameter blocks: (u_0, d_1) for k = 1, (d_{k-1}, u_{k-1}, d_k) otherwise.
*/
class ShootingStageCost final : public ceres::CostFunction
{
public:
  ShootingStageCost(const OcpSettings *s, int k, const State *x0, const std::vector<State> *xbar);
  bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
  const OcpSettings *m_s;
  int m_k;
  const State *m_x0;
  const std::vector<State> *m_xbar; // nominal states, index j for x_j (index 0 unused)
};

} // namespace vpNMPCInternal
#endif
