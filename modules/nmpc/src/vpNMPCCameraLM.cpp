// CameraLM (vpNMPCCameraOcp.h): Levenberg-Marquardt on the solver rows of vpServoNMPCCamera's horizon with a
// stage-wise (Riccati) linear solve. The outer iteration is the minimiser of vpNMPCLevenbergMarquardt.h (Ceres'
// trust-region Levenberg-Marquardt with Jacobi scaling, box constraints by projection and Ceres' projected Armijo line
// search with cubic interpolation); only the linearisation and the linear algebra are the camera model's.
#include "vpNMPCCameraOcp.h"
#include "vpNMPCLevenbergMarquardt.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace vpNMPCCameraInternal {
namespace {
using namespace vpNMPCLevenbergMarquardt;

/*!
  X <- (L L^T)^{-1} X for the Cholesky factor L (6x6, lower): forward then backward substitution, unrolled on the
  fixed sizes (Eigen's LLT::solve() of a matrix right-hand side goes through its blocked triangular solver, whose
  set-up costs more than this whole solve).
*/
template <int C> void cholSolveInPlace(const Mat6 &L, Eigen::Matrix<double, 6, C> &X)
{
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < i; ++j)
      X.row(i) -= L(i, j) * X.row(j);
    X.row(i) /= L(i, i);
  }
  for (int i = 5; i >= 0; --i) {
    for (int j = i + 1; j < 6; ++j)
      X.row(i) -= L(j, i) * X.row(j);
    X.row(i) /= L(i, i);
  }
}
} // namespace

void CameraLM::resize(int N)
{
  resizeWorkspace(N, 6 * N);
  const size_t n = static_cast<size_t>(N), nu = static_cast<size_t>(6 * N);
  for (std::vector<Mat6> *v : {&m_A, &m_B, &m_W})
    v->resize(n);
  m_gx.resize(n);
  m_K.resize(n);
  m_kff.resize(n);
  for (std::vector<double> *v : {&m_resIn, &m_lDiag, &m_lOff, &m_hDiag, &m_hOff, &m_gIn})
    v->resize(nu);
}

bool CameraLM::linearize(const CameraProblem &s, const double *U)
{
  const int N = m_N, M = s.M();
  Vec6 d = Vec6::Zero();
  Eigen::Matrix<double, kSolverPointRows, 6> G;
  double r[kSolverPointRows];
  double c = 0;
  rolloutPoses(
      s, U,
      [&](int k) {
        return PoseStepJacobian{&m_A[static_cast<size_t>(k)], &m_B[static_cast<size_t>(k)]};
      },
      [&](int k, const Pose &T) {
        const size_t i = static_cast<size_t>(k);
        Mat6 &W = m_W[i];
        Vec6 &gx = m_gx[i];
        W.setZero();
        gx.setZero();
        for (int p = 0; p < M; ++p) {
          const PointRef &ref = s.points[static_cast<size_t>(p)];
          pointSolverRows(s, k + 1, ref, T.apply(ref.p0), r, &G);
          const Eigen::Map<const Eigen::Matrix<double, kSolverPointRows, 1>> rv(r);
          W.noalias() += G.transpose() * G;
          gx.noalias() += G.transpose() * rv;
          c += rv.squaredNorm();
        }
        double *rin = m_resIn.data() + 6 * k;
        inputSolverRows(s, k, U, d, rin);
        for (int j = 0; j < 6; ++j)
          c += rin[j] * rin[j];
      });
  m_cost = 0.5 * c;
  if (!std::isfinite(m_cost))
    return false;
  // The input rows J_in = L^T per axis (row k: l_kk at twist k, l_(k+1)k at twist k + 1): J_in^T J_in = L L^T (its
  // diagonal and the coupling of twists k and k + 1) and J_in^T r_in.
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < 6; ++j) {
      const size_t q = static_cast<size_t>(6 * k + j);
      m_lDiag[q] = s.inDiag[q];
      m_lOff[q] = k + 1 < N ? s.inOff[q] : 0.0;
      m_hDiag[q] = s.inDiag[q] * s.inDiag[q] + (k > 0 ? s.inOff[q - 6] * s.inOff[q - 6] : 0.0);
      m_hOff[q] = s.inDiag[q] * m_lOff[q];
      m_gIn[q] = s.inDiag[q] * m_resIn[q] + (k > 0 ? s.inOff[q - 6] * m_resIn[q - 6] : 0.0);
      m_g[q] = m_gIn[q];
    }
  // Backward: adjoint lambda (gradient) and Lyapunov L (column norms) over the stages N .. 1.
  Vec6 lambda = Vec6::Zero();
  Mat6 L = Mat6::Zero();
  backwardRecursions(
      m_gx, m_W, m_A, lambda, L,
      [](const Mat6 &A, const Vec6 &gx, Vec6 &y, Mat6 &Y) {
        y = gx + A.transpose() * y;
        const Mat6 YA = Y * A;
        Y.noalias() = A.transpose() * YA;
      },
      [&](int k, const Vec6 &y, const Mat6 &Y) {
        const Mat6 &B = m_B[static_cast<size_t>(k)];
        Eigen::Map<Vec6> g(m_g.data() + 6 * k);
        g.noalias() += B.transpose() * y;
        const Mat6 LB = Y * B;
        for (int j = 0; j < 6; ++j)
          m_colNorm2[static_cast<size_t>(6 * k + j)] =
              B.col(j).dot(LB.col(j)) + m_hDiag[static_cast<size_t>(6 * k + j)];
      });
  return allFinite(m_g);
}

bool CameraLM::dampedStep(const double *damping, double *du, double &modelDecrease)
{
  const int N = m_N;
  Eigen::LLT<Mat6> llt;
  // Value function of the stages after k, 1/2 s^T P s + p^T s over s = (dd_{k+1}, du_k) (zero after stage N).
  Mat12 P = Mat12::Zero();
  Vec12 p = Vec12::Zero();
  for (int k = N - 1; k >= 0; --k) {
    const size_t i = static_cast<size_t>(k);
    // The state cost of stage k + 1.
    P.topLeftCorner<6, 6>() += m_W[i];
    p.head<6>() += m_gx[i];
    const Mat6 &A = m_A[i], &B = m_B[i];
    // s' = (A dd_k + B du_k, du_k): Quu = [B; I]^T P [B; I] + H_in(k, k) + damping, qu = [B; I]^T p + g_in(k);
    // M1 = [B; I]^T P restricted to the dd columns.
    const Mat6 M1 = B.transpose() * P.topLeftCorner<6, 6>() + P.bottomLeftCorner<6, 6>();
    Mat6 Quu = M1 * B + B.transpose() * P.topRightCorner<6, 6>() + P.bottomRightCorner<6, 6>();
    Vec6 qu = B.transpose() * p.head<6>() + p.tail<6>();
    for (int j = 0; j < 6; ++j) {
      const size_t q = static_cast<size_t>(6 * k + j);
      Quu(j, j) += m_hDiag[q] + damping[q];
      qu[j] += m_gIn[q];
    }
    llt.compute(Quu);
    if (llt.info() != Eigen::Success)
      return false;
    const Mat6 Lq = llt.matrixL();
    Eigen::Matrix<double, 6, 1> kff = -qu;
    cholSolveInPlace<1>(Lq, kff);
    m_kff[i] = kff;
    if (k == 0)
      break; // s_0 = 0: no feedback, no value function before stage 0
    // Cross terms with s = (dd_k, du_{k-1}): [B; I]^T P [A 0; 0 0] = [M1 A, 0], and H_in(k, k - 1) on du_{k-1}.
    Mat6x12 Qus;
    Qus.leftCols<6>().noalias() = M1 * A;
    Qus.rightCols<6>().setZero();
    for (int j = 0; j < 6; ++j)
      Qus(j, 6 + j) = m_hOff[static_cast<size_t>(6 * (k - 1) + j)];
    Mat6x12 &K = m_K[i];
    K = -Qus;
    cholSolveInPlace<12>(Lq, K);
    // P <- [A^T Pxx A, 0; 0, 0] + Qus^T K, p <- [A^T px; 0] + Qus^T kff.
    const Mat6 PA = P.topLeftCorner<6, 6>() * A;
    const Vec6 px = p.head<6>();
    P.setZero();
    P.topLeftCorner<6, 6>().noalias() = A.transpose() * PA;
    P.noalias() += Qus.transpose().lazyProduct(K); // coefficient-based: 12x6x12 would take Eigen's blocked GEMM
    P = 0.5 * (P + P.transpose()).eval();
    p.setZero();
    p.head<6>().noalias() = A.transpose() * px;
    p.noalias() += Qus.transpose() * m_kff[i];
  }
  // Forward: the twists of the step and the model decrease, stage by stage (point rows from their quadratic model
  // g^T dd + 1/2 dd^T W dd, input rows from J_in du).
  Vec12 st = Vec12::Zero();
  double dec = 0;
  for (int k = 0; k < N; ++k) {
    const size_t i = static_cast<size_t>(k);
    const Vec6 d = forwardInput<6>(k, m_kff[i], m_K[i], st, du);
    const Vec6 dd = m_A[i] * st.head<6>() + m_B[i] * d;
    dec -= m_gx[i].dot(dd) + 0.5 * dd.dot(m_W[i] * dd);
    st.head<6>() = dd;
    st.tail<6>() = d;
  }
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < 6; ++j) {
      const size_t q = static_cast<size_t>(6 * k + j);
      const double z = m_lDiag[q] * du[q] + (k + 1 < N ? m_lOff[q] * du[q + 6] : 0.0);
      dec -= z * (m_resIn[q] + 0.5 * z);
    }
  return finiteStep(du, dec, modelDecrease);
}

double CameraLM::cost(const CameraProblem &s, const double *U) const
{
  Vec6 d = Vec6::Zero();
  double r[kSolverPointRows], rin[6];
  double sum = 0;
  rolloutPoses(
      s, U, [](int) { return PoseStepJacobian{}; },
      [&](int k, const Pose &T) {
        for (const PointRef &ref : s.points) {
          pointSolverRows(s, k + 1, ref, T.apply(ref.p0), r, nullptr);
          for (double v : r)
            sum += v * v;
        }
        inputSolverRows(s, k, U, d, rin);
        for (double v : rin)
          sum += v * v;
      });
  return std::isfinite(sum) ? 0.5 * sum : std::numeric_limits<double>::infinity();
}

double CameraLM::directionalDerivative(const CameraProblem &s, const double *U, const double *dU) const
{
  Mat6 A, B;
  Vec6 d = Vec6::Zero(), dd = Vec6::Zero();
  Eigen::Matrix<double, kSolverPointRows, 6> G;
  double r[kSolverPointRows], rin[6];
  double sum = 0;
  rolloutPoses(
      s, U,
      [&](int) {
        return PoseStepJacobian{&A, &B};
      },
      [&](int k, const Pose &T) {
        const Vec6 ddn = A * dd + B * Eigen::Map<const Vec6>(dU + 6 * k);
        dd = ddn;
        for (const PointRef &ref : s.points) {
          pointSolverRows(s, k + 1, ref, T.apply(ref.p0), r, &G);
          sum += Eigen::Map<const Eigen::Matrix<double, kSolverPointRows, 1>>(r).dot(G * dd);
        }
        inputSolverRows(s, k, U, d, rin);
        for (int j = 0; j < 6; ++j) {
          const size_t q = static_cast<size_t>(6 * k + j);
          sum += rin[j] * (s.inDiag[q] * dU[q] + (k + 1 < s.N ? s.inOff[q] * dU[q + 6] : 0.0));
        }
      });
  return std::isfinite(sum) ? sum : std::numeric_limits<double>::quiet_NaN();
}

vpNMPCLevenbergMarquardt::StagewiseLMSummary CameraLM::solve(const CameraProblem &s, double *U,
                                                             const vpNMPCLevenbergMarquardt::StagewiseLMOptions &o)
{
  const vpNMPCLevenbergMarquardt::StageBox<6> box{-s.xiMax, s.xiMax};
  return minimise(
      *this, s.N, box, U, o, [&](const double *x) { return linearize(s, x); },
      [&](const double *y) { return cost(s, y); },
      [&](const double *y, const double *dy) { return directionalDerivative(s, y, dy); });
}

} // namespace vpNMPCCameraInternal
