/*
 * Evaluation of a ceres::CostFunction of the OCPs on parameter blocks held as vectors, for the finite-difference
 * tests of the stage and horizon costs: the pointer arrays ceres::CostFunction::Evaluate() takes, built in one place.
 *
 *   std::vector<std::vector<double>> J;
 *   std::vector<double> r, rp;
 *   ASSERT_TRUE(nmpcEvaluate(cost, par, r, &J)); // r and J[b] (rows x size of block b, row-major)
 *   ASSERT_TRUE(nmpcEvaluate(cost, perturbed, rp));
 *   ASSERT_TRUE(nmpcEvaluateAround(cost, U, j, 1e-6, rp, rm)); // one block: r(U +- h e_j)
 */
#ifndef NMPC_COST_EVALUATION_H
#define NMPC_COST_EVALUATION_H

#include <ceres/cost_function.h>

#include <cstddef>
#include <vector>

/*!
  Residuals r of cost at the parameter blocks par and, when J is not null, the Jacobian of each block (J[b]: rows x
  par[b].size(), row-major). False when the cost function fails.
*/
inline bool nmpcEvaluate(const ceres::CostFunction &cost, const std::vector<std::vector<double>> &par,
                         std::vector<double> &r, std::vector<std::vector<double>> *J = nullptr)
{
  const std::size_t nb = par.size(), rows = static_cast<std::size_t>(cost.num_residuals());
  std::vector<const double *> p(nb);
  std::vector<double *> jp(nb, nullptr);
  if (J)
    J->resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    p[b] = par[b].data();
    if (J) {
      (*J)[b].assign(rows * par[b].size(), 0.0);
      jp[b] = (*J)[b].data();
    }
  }
  r.assign(rows, 0.0);
  return cost.Evaluate(p.data(), r.data(), J ? jp.data() : nullptr);
}

//! Residuals of the one-block cost at U + h e_j (rp) and at U - h e_j (rm): a central difference along variable j.
inline bool nmpcEvaluateAround(const ceres::CostFunction &cost, const std::vector<double> &U, std::size_t j, double h,
                               std::vector<double> &rp, std::vector<double> &rm)
{
  std::vector<std::vector<double>> up{U}, um{U};
  up[0][j] += h;
  um[0][j] -= h;
  return nmpcEvaluate(cost, up, rp) && nmpcEvaluate(cost, um, rm);
}

#endif
