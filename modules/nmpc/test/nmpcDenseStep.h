/*
 * The independent truth of the stage-wise LM solvers' linear algebra (vpNMPCHorizonLM.h, CameraLM in
 * vpNMPCCameraOcp.h): the dense Jacobian of the horizon cost (a one-block ceres::CostFunction, itself checked against
 * finite differences), its gradient and column norms, and the damped Gauss-Newton step by Eigen's dense LDL^T of the
 * normal equations.
 *
 *   nmpcDenseStep t;
 *   ASSERT_TRUE(nmpcDenseDampedStep(cost, U, t));
 *   ASSERT_TRUE(lm.dampedStep(t.damping.data(), step.data(), dec)); // after lm.linearize(...)
 *   nmpcExpectSameStep(lm, step, dec, t, N);
 */
#ifndef NMPC_DENSE_STEP_H
#define NMPC_DENSE_STEP_H

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

struct nmpcDenseStep
{
  Eigen::VectorXd r;            //!< residuals at U
  Eigen::VectorXd gradient;     //!< J^T r
  Eigen::VectorXd columnNorms2; //!< diag(J^T J)
  Eigen::VectorXd damping;      //!< 1e-3 max(diag(J^T J), 1e-6) + 1e-9 j: distinct per column
  Eigen::VectorXd du;           //!< (J^T J + diag(damping)) du = -J^T r
  double decrease = 0;          //!< model decrease -(J du)^T (r + J du / 2)
};

//! The dense truth at U of the one-block cost; false when the cost function fails.
inline bool nmpcDenseDampedStep(const ceres::CostFunction &cost, const std::vector<double> &U, nmpcDenseStep &t)
{
  const int m = cost.num_residuals(), n = static_cast<int>(U.size());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(m, n);
  t.r.resize(m);
  const double *par[1] = {U.data()};
  double *jac[1] = {J.data()};
  if (!cost.Evaluate(par, t.r.data(), jac))
    return false;
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  t.gradient = J.transpose() * t.r;
  t.columnNorms2 = JtJ.diagonal();
  t.damping.resize(n);
  for (int j = 0; j < n; ++j)
    t.damping[j] = 1e-3 * std::max(JtJ(j, j), 1e-6) + 1e-9 * j;
  Eigen::MatrixXd A = JtJ;
  A.diagonal() += t.damping;
  t.du = A.ldlt().solve(-t.gradient);
  const Eigen::VectorXd Jdu = J * t.du;
  t.decrease = -Jdu.dot(t.r + 0.5 * Jdu);
  return true;
}

//! The solver's gradient, column norms, step and model decrease (after linearize() and dampedStep()) against t.
template <typename LM>
void nmpcExpectSameStep(const LM &lm, const std::vector<double> &step, double dec, const nmpcDenseStep &t, int N)
{
  const Eigen::VectorXd &g = t.gradient, &du = t.du;
  for (int j = 0; j < static_cast<int>(step.size()); ++j) {
    const std::size_t i = static_cast<std::size_t>(j);
    const double c2 = t.columnNorms2[j];
    EXPECT_NEAR(lm.gradient()[i], g[j], 1e-9 * (1 + g.lpNorm<Eigen::Infinity>())) << "N " << N << " col " << j;
    EXPECT_NEAR(lm.columnNorms2()[i], c2, 1e-9 * (1 + c2)) << "N " << N << " col " << j;
    EXPECT_NEAR(step[i], du[j], 1e-7 * (1 + du.lpNorm<Eigen::Infinity>())) << "N " << N << " col " << j;
  }
  EXPECT_NEAR(dec, t.decrease, 1e-8 * (1 + std::abs(t.decrease)));
}

#endif
