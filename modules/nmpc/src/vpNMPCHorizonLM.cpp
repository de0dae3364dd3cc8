#include "vpNMPCHorizonLM.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace vpNMPCInternal {
namespace {
using namespace vpNMPCLevenbergMarquardt;

// Products with a step Jacobian A, using its block structure (vpNMPCModel.cpp, step()): in the error state
// [dv, dtheta, drho], A = [Avv Avt 0; 0 Att 0; Arv Art I] (velocity and relative position do not feed the attitude,
// rho enters only itself). About half the flops of the dense 9x9 products; the dense-equality test of
// testNMPCHorizonLM checks them.
template <int R> using RowsBy9 = Eigen::Matrix<double, R, 9>;
//! Y = X A
template <int R> void timesA(const RowsBy9<R> &X, const Mat9 &A, RowsBy9<R> &Y)
{
  const auto Xv = X.template middleCols<3>(0), Xt = X.template middleCols<3>(3), Xr = X.template middleCols<3>(6);
  Y.template middleCols<3>(0).noalias() = Xv.lazyProduct(A.block<3, 3>(0, 0)) + Xr.lazyProduct(A.block<3, 3>(6, 0));
  Y.template middleCols<3>(3).noalias() =
      Xv.lazyProduct(A.block<3, 3>(0, 3)) + Xt.lazyProduct(A.block<3, 3>(3, 3)) + Xr.lazyProduct(A.block<3, 3>(6, 3));
  Y.template middleCols<3>(6) = Xr;
}
//! P = A^T Y (Y 9x9)
void transposeATimes(const Mat9 &A, const Mat9 &Y, Mat9 &P)
{
  const auto Yv = Y.middleRows<3>(0), Yt = Y.middleRows<3>(3), Yr = Y.middleRows<3>(6);
  P.middleRows<3>(0).noalias() =
      A.block<3, 3>(0, 0).transpose().lazyProduct(Yv) + A.block<3, 3>(6, 0).transpose().lazyProduct(Yr);
  P.middleRows<3>(3).noalias() = A.block<3, 3>(0, 3).transpose().lazyProduct(Yv) +
                                 A.block<3, 3>(3, 3).transpose().lazyProduct(Yt) +
                                 A.block<3, 3>(6, 3).transpose().lazyProduct(Yr);
  P.middleRows<3>(6) = Yr;
}
//! A^T y
Eigen::Matrix<double, 9, 1> transposeATimes(const Mat9 &A, const Eigen::Matrix<double, 9, 1> &y)
{
  Eigen::Matrix<double, 9, 1> z;
  z.head<3>() = A.block<3, 3>(0, 0).transpose() * y.head<3>() + A.block<3, 3>(6, 0).transpose() * y.tail<3>();
  z.segment<3>(3) = A.block<3, 3>(0, 3).transpose() * y.head<3>() + A.block<3, 3>(3, 3).transpose() * y.segment<3>(3) +
                    A.block<3, 3>(6, 3).transpose() * y.tail<3>();
  z.tail<3>() = y.tail<3>();
  return z;
}
//! A x
Eigen::Matrix<double, 9, 1> timesA(const Mat9 &A, const Eigen::Matrix<double, 9, 1> &x)
{
  Eigen::Matrix<double, 9, 1> z;
  z.head<3>() = A.block<3, 3>(0, 0) * x.head<3>() + A.block<3, 3>(0, 3) * x.segment<3>(3);
  z.segment<3>(3) = A.block<3, 3>(3, 3) * x.segment<3>(3);
  z.tail<3>() = A.block<3, 3>(6, 0) * x.head<3>() + A.block<3, 3>(6, 3) * x.segment<3>(3) + x.tail<3>();
  return z;
}
} // namespace

void HorizonLM::resize(int N)
{
  resizeWorkspace(N, 4 * N);
  const size_t n = static_cast<size_t>(N);
  m_A.resize(n);
  m_W.resize(n);
  m_K9.resize(1);
  m_B.resize(n);
  m_J.resize(n);
  m_C.resize(n);
  m_K.resize(n);
  m_R0.resize(n);
  m_gx.resize(n);
  m_gu.resize(n);
  m_kff.resize(n);
  m_res.resize(static_cast<size_t>(kStageRows * N));
}

bool HorizonLM::dampedStep(const double *damping, double *du, double &modelDecrease)
{
  const int N = m_N;
  // Value function of the states after k, 1/2 dx^T P dx + p^T dx (zero after x_N).
  Mat9 P = Mat9::Zero();
  Vec9 p = Vec9::Zero();
  Eigen::LLT<Mat4> llt;
  for (int k = N - 1; k >= 0; --k) {
    const size_t i = static_cast<size_t>(k);
    const Mat9 M = m_W[i] + P;
    const Vec9 m = m_gx[i] + p;
    const Mat94 &B = m_B[i];
    const Mat94 MB = M.lazyProduct(B);
    const Mat4 CB = m_C[i].lazyProduct(B);
    Mat4 Quu = B.transpose().lazyProduct(MB);
    Quu += CB + CB.transpose() + m_R0[i];
    for (int j = 0; j < 4; ++j)
      Quu(j, j) += damping[4 * k + j];
    const Vec4 qu = B.transpose().lazyProduct(m) + m_gu[i];
    llt.compute(Quu);
    if (llt.info() != Eigen::Success)
      return false;
    m_kff[i] = -llt.solve(qu);
    if (k == 0)
      break; // dx_0 = 0: no feedback, no value function at x_0
    const Mat9 &A = m_A[i];
    const Mat49 F = MB.transpose() + m_C[i];
    Mat49 Qux;
    timesA<4>(F, A, Qux);
    m_K[i] = -llt.solve(Qux);
    Mat9 MA;
    timesA<9>(M, A, MA);
    transposeATimes(A, MA, P);
    P.noalias() += Qux.transpose().lazyProduct(m_K[i]);
    P = 0.5 * (P + P.transpose()).eval();
    p = transposeATimes(A, m);
    p.noalias() += Qux.transpose().lazyProduct(m_kff[i]);
  }
  // Forward: the controls and states of the step, and the model decrease from J du stage by stage.
  Vec9 dx = Vec9::Zero();
  double dec = 0;
  for (int k = 0; k < N; ++k) {
    const size_t i = static_cast<size_t>(k);
    const Vec4 d = forwardInput<4>(k, m_kff[i], m_K[i], dx, du);
    const Vec9 dxn = timesA(m_A[i], dx) + m_B[i].lazyProduct(d);
    dx = dxn;
    const StageJacobian &J = m_J[i];
    const Vec13 z = J.G.lazyProduct(dx) + J.H.lazyProduct(d);
    const Vec4r zu = J.Hu * d;
    const Eigen::Map<const Vec13> r(m_res.data() + kStageRows * k);
    const Eigen::Map<const Vec4r> ru(m_res.data() + kStageRows * k + kStateRows);
    dec -= z.dot(r + 0.5 * z) + zu.dot(ru + 0.5 * zu);
  }
  return finiteStep(du, dec, modelDecrease);
}

bool HorizonLM::linearize(const OcpProblem &s, const State &x0, const double *U)
{
  StepJacobian SJ;
  double c = 0;
  rolloutStages(
      s, x0, U,
      [&](int k) {
        return StageOutput{m_res.data() + kStageRows * k, &m_J[static_cast<size_t>(k)], &SJ};
      },
      [&](int k, const State &, const StageOutput &o) {
        const size_t i = static_cast<size_t>(k);
        m_A[i] = SJ.A;
        m_B[i] = SJ.B;
        const StageJacobian &J = *o.jacobian;
        const Eigen::Map<const Vec13> r(o.rows);
        const Eigen::Map<const Vec4r> ru(o.rows + kStateRows);
        m_W[i].noalias() = J.G.transpose().lazyProduct(J.G);
        m_C[i].noalias() = J.H.transpose().lazyProduct(J.G);
        m_R0[i].noalias() = J.H.transpose().lazyProduct(J.H);
        m_R0[i].noalias() += J.Hu.transpose().lazyProduct(J.Hu);
        m_gx[i].noalias() = J.G.transpose().lazyProduct(r);
        m_gu[i].noalias() = J.H.transpose().lazyProduct(r);
        m_gu[i].noalias() += J.Hu.transpose().lazyProduct(ru);
        c += r.squaredNorm() + ru.squaredNorm();
      });
  m_cost = 0.5 * c;
  if (!std::isfinite(m_cost))
    return false;
  // Backward: adjoint lambda (gradient) and Lyapunov L (column norms), both over the states x_N .. x_1.
  Vec9 lambda = Vec9::Zero();
  Mat9 &L = m_K9[0];
  L.setZero();
  backwardRecursions(
      m_gx, m_W, m_A, lambda, L,
      [](const Mat9 &A, const Vec9 &gx, Vec9 &y, Mat9 &Y) {
        y = gx + transposeATimes(A, y);
        Mat9 YA;
        timesA<9>(Y, A, YA);
        transposeATimes(A, YA, Y);
      },
      [&](int k, const Vec9 &y, const Mat9 &Y) {
        const size_t i = static_cast<size_t>(k);
        const Mat94 &B = m_B[i];
        Eigen::Map<Vec4>(m_g.data() + 4 * k).noalias() = B.transpose().lazyProduct(y) + m_gu[i];
        const Mat94 LB = Y.lazyProduct(B);
        const Mat4 CB = m_C[i].lazyProduct(B);
        for (int j = 0; j < 4; ++j)
          m_colNorm2[static_cast<size_t>(4 * k + j)] = B.col(j).dot(LB.col(j)) + 2 * CB(j, j) + m_R0[i](j, j);
      });
  return allFinite(m_g);
}

double HorizonLM::cost(const OcpProblem &s, const State &x0, const double *U) const
{
  std::array<double, kStageRows> r;
  double sum = 0;
  rolloutStages(
      s, x0, U, [&](int) { return StageOutput{r.data()}; },
      [&](int, const State &, const StageOutput &) {
        for (double v : r)
          sum += v * v;
      });
  return std::isfinite(sum) ? 0.5 * sum : std::numeric_limits<double>::infinity();
}

double HorizonLM::directionalDerivative(const OcpProblem &s, const State &x0, const double *U, const double *d) const
{
  StepJacobian SJ;
  StageJacobian J;
  std::array<double, kStageRows> res;
  Vec9 dx = Vec9::Zero();
  double dd = 0;
  rolloutStages(
      s, x0, U,
      [&](int) {
        return StageOutput{res.data(), &J, &SJ};
      },
      [&](int k, const State &, const StageOutput &) {
        const Eigen::Map<const Vec4> du(d + 4 * k);
        const Vec9 dxn = timesA(SJ.A, dx) + SJ.B.lazyProduct(du);
        dx = dxn;
        const Eigen::Map<const Vec13> r(res.data());
        const Eigen::Map<const Vec4r> ru(res.data() + kStateRows);
        dd += r.dot(J.G.lazyProduct(dx) + J.H.lazyProduct(du)) + ru.dot(J.Hu * du);
      });
  return std::isfinite(dd) ? dd : std::numeric_limits<double>::quiet_NaN();
}

vpNMPCLevenbergMarquardt::StagewiseLMSummary HorizonLM::solve(const OcpProblem &s, const State &x0, double *U,
                                                              const vpNMPCLevenbergMarquardt::StagewiseLMOptions &o)
{
  const vpNMPCLevenbergMarquardt::StageBox<4> box{s.uMin, s.uMax};
  return minimise(
      *this, s.N, box, U, o, [&](const double *x) { return linearize(s, x0, x); },
      [&](const double *y) { return cost(s, x0, y); },
      [&](const double *y, const double *dy) { return directionalDerivative(s, x0, y, dy); });
}

} // namespace vpNMPCInternal
