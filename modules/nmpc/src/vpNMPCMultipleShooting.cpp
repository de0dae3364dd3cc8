#include "vpNMPCMultipleShooting.h"

#include <cmath>

namespace vpNMPCInternal {
namespace {
using Vec9 = Eigen::Matrix<double, 9, 1>;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// d (x [+] d') / d d' at d' = d, in the right-perturbation error coordinates of x [+] d.
Mat9 boxplusJacobian(const double *d)
{
  Mat9 P = Mat9::Identity();
  P.block<3, 3>(3, 3) = rightJacobianSO3(Eigen::Map<const Vec3>(d + 3));
  return P;
}
} // namespace

ShootingStageCost::ShootingStageCost(const OcpSettings *s, int k, const State *x0, const std::vector<State> *xbar)
    : m_s(s), m_k(k), m_x0(x0), m_xbar(xbar)
{
  set_num_residuals(kShootingRows);
  if (k > 1)
    mutable_parameter_block_sizes()->push_back(9);
  mutable_parameter_block_sizes()->push_back(4);
  mutable_parameter_block_sizes()->push_back(9);
}

bool ShootingStageCost::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
  const OcpSettings &s = *m_s;
  const bool first = m_k == 1;
  const double *dPrev = first ? nullptr : parameters[0];
  const double *uPtr = parameters[first ? 0 : 1];
  const double *dCur = parameters[first ? 1 : 2];
  const std::vector<State> &xbar = *m_xbar;
  const State xPrev = first ? *m_x0 : boxplus(xbar[static_cast<size_t>(m_k - 1)], Eigen::Map<const Vec9>(dPrev));
  const State x = boxplus(xbar[static_cast<size_t>(m_k)], Eigen::Map<const Vec9>(dCur));
  const Eigen::Map<const Vec4> u(uPtr);

  double **J = jacobians;
  const bool jac = J != nullptr;
  StepJacobian SJ;
  State f;
  stageStep(s, m_k - 1, xPrev, u, f, jac ? &SJ : nullptr);

  StageJacobian G;
  evaluateStage(s, m_k, x, u, residuals, jac ? &G : nullptr);
  const Vec9 e = boxminus(x, f);
  Eigen::Map<Vec9> defect(residuals + kStageRows);
  defect = s.sDefect * e;
  for (int i = 0; i < kShootingRows; ++i)
    if (!std::isfinite(residuals[i]))
      return false;
  if (!jac)
    return true;

  // d defect / d(error state of x_k) = w diag(I, Jr^-1(e), I); / d(error state of f) = -w diag(I, Jl^-1(e), I),
  // Jl^-1(e) = Jr^-1(e)^T.
  const Mat3 JrInv = rightJacobianInvSO3(e.segment<3>(3));
  Mat9 Dx = Mat9::Identity(), Df = Mat9::Identity();
  Dx.block<3, 3>(3, 3) = JrInv;
  Df.block<3, 3>(3, 3) = JrInv.transpose();
  Dx *= s.sDefect;
  Df *= -s.sDefect;

  double *Jprev = first ? nullptr : J[0];
  double *Ju = J[first ? 0 : 1];
  double *Jcur = J[first ? 1 : 2];
  if (Jcur) {
    Eigen::Map<Eigen::Matrix<double, kShootingRows, 9, Eigen::RowMajor>> M(Jcur);
    const Mat9 P = boxplusJacobian(dCur);
    M.topRows<kStateRows>().noalias() = G.G * P;
    M.middleRows<kInputRows>(kStateRows).setZero();
    M.bottomRows<kDefectRows>().noalias() = Dx * P;
  }
  if (Ju) {
    Eigen::Map<Eigen::Matrix<double, kShootingRows, 4, Eigen::RowMajor>> M(Ju);
    M.topRows<kStateRows>() = G.H;
    M.middleRows<kInputRows>(kStateRows) = G.Hu;
    M.bottomRows<kDefectRows>().noalias() = Df * SJ.B;
  }
  if (Jprev) {
    Eigen::Map<Eigen::Matrix<double, kShootingRows, 9, Eigen::RowMajor>> M(Jprev);
    M.topRows<kStageRows>().setZero();
    M.bottomRows<kDefectRows>().noalias() = Df * SJ.A * boxplusJacobian(dPrev);
  }
  return true;
}

} // namespace vpNMPCInternal
