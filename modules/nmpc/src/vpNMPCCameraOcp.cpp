#include "vpNMPCCameraOcp.h"
#include "vpNMPCCeresOptions.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vpNMPCCameraInternal {
namespace {
inline double scalarPart(double x)
{
  return x;
}
template <class J> double scalarPart(const J &x)
{
  return x.a;
}

template <class T> Eigen::Matrix<T, 3, 3> hat(const Eigen::Matrix<T, 3, 1> &w)
{
  Eigen::Matrix<T, 3, 3> K;
  K << T(0), -w.z(), w.y(), w.z(), T(0), -w.x(), -w.y(), w.x(), T(0);
  return K;
}

//! Closed-form SE(3) exponential of (rho, phi) = xi dt: R = I + A K + B K^2, t = (I + B K + C K^2) rho, K = [phi]x,
//! with A = sin(th)/th, B = (1 - cos th)/th^2, C = (th - sin th)/th^3 (series below th^2 = 1e-2, where C would
//! cancel catastrophically).
template <class T>
void expSE3T(const Eigen::Matrix<T, 6, 1> &xi, double dt, Eigen::Matrix<T, 3, 3> &R, Eigen::Matrix<T, 3, 1> &t)
{
  const Eigen::Matrix<T, 3, 1> rho = xi.template head<3>() * T(dt), phi = xi.template tail<3>() * T(dt);
  const T th2 = phi.squaredNorm();
  T A, B, C;
  if (scalarPart(th2) < 1e-2) {
    const T x = th2, x2 = th2 * th2, x3 = x2 * th2;
    A = T(1) - x / 6.0 + x2 / 120.0 - x3 / 5040.0;
    B = T(0.5) - x / 24.0 + x2 / 720.0 - x3 / 40320.0;
    C = T(1.0 / 6.0) - x / 120.0 + x2 / 5040.0 - x3 / 362880.0;
  } else {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const T th = sqrt(th2);
    A = sin(th) / th;
    B = (T(1) - cos(th)) / th2;
    C = (th - sin(th)) / (th2 * th);
  }
  const Eigen::Matrix<T, 3, 3> K = hat<T>(phi), K2 = K * K, I = Eigen::Matrix<T, 3, 3>::Identity();
  R = I + A * K + B * K2;
  t = (I + B * K + C * K2) * rho;
}

//! n [-] n* = N*^T theta(n* -> n) for the point p (not necessarily unit), templated for the Jacobian by jets.
template <class T> void tangentError(const Eigen::Matrix<T, 3, 1> &p, const PointRef &ref, T e[2])
{
  using std::atan2;
  using std::sqrt;
  const T r = sqrt(p.squaredNorm() + T(1e-24));
  const Eigen::Matrix<T, 3, 1> n = p / r, a = ref.nStar.cast<T>();
  Eigen::Matrix<T, 3, 1> c = a.cross(n);
  c -= c.dot(a) * a; // keep the axis in the tangent plane of n* despite rounding
  const T s2 = c.squaredNorm(), d = a.dot(n);
  Eigen::Matrix<T, 3, 1> th;
  if (scalarPart(s2) < 1e-24) {
    th = scalarPart(d) > 0 ? c : Eigen::Matrix<T, 3, 1>(ref.fallback.cast<T>() * T(M_PI));
  } else {
    const T s = sqrt(s2);
    th = c * (atan2(s, d) / s);
  }
  e[0] = ref.NStar.col(0).cast<T>().dot(th);
  e[1] = ref.NStar.col(1).cast<T>().dot(th);
}
} // namespace

Pose expSE3(const Vec6 &xi, double dt)
{
  Pose E;
  expSE3T<double>(xi, dt, E.R, E.t);
  return E;
}

void stepPose(const Pose &T, const Vec6 &xi, double dt, Pose &Tn, Mat6 *A, Mat6 *B)
{
  Mat3 RE;
  Vec3 tE;
  expSE3T<double>(xi, dt, RE, tE);
  const Mat3 RF = RE.transpose();
  const Vec3 tF = -RF * tE;
  Tn.R = RF * T.R;
  Tn.t = RF * T.t + tF;
  if (A) {
    // Ad(F) = [R_F, [t_F]x R_F; 0, R_F]
    A->setZero();
    A->topLeftCorner<3, 3>() = RF;
    A->topRightCorner<3, 3>() = hat<double>(tF) * RF;
    A->bottomRightCorner<3, 3>() = RF;
  }
  if (B) {
    // F(xi) = Exp(zeta), zeta = (rho, phi) = -dt xi: F(xi + dxi) = Exp(J_l(zeta) (-dt dxi)) F(xi), so B = -dt J_l(zeta)
    // with the left Jacobian of SE(3) J_l = [J, Q; 0, J] (J the left Jacobian of SO(3), the V of the exponential;
    // Q Barfoot's coupling block), closed form with series below th^2 = 1e-2 as in expSE3T().
    const Vec3 rho = -dt * xi.head<3>(), phi = -dt * xi.tail<3>();
    const double th2 = phi.squaredNorm();
    double a1, a2, c2,
        c3; // (1 - cos)/th^2, (th - sin)/th^3, (th^2 + 2 cos - 2)/(2 th^4), (2 th - 3 sin + th cos)/(2 th^5)
    if (th2 < 1e-2) {
      const double x = th2, x2 = th2 * th2, x3 = x2 * th2;
      a1 = 0.5 - x / 24.0 + x2 / 720.0 - x3 / 40320.0;
      a2 = 1.0 / 6.0 - x / 120.0 + x2 / 5040.0 - x3 / 362880.0;
      c2 = 1.0 / 24.0 - x / 720.0 + x2 / 40320.0 - x3 / 3628800.0;
      c3 = 1.0 / 120.0 - x / 2520.0 + x2 / 120960.0 - x3 / 9979200.0;
    } else {
      const double th = std::sqrt(th2), sn = std::sin(th), cs = std::cos(th);
      a1 = (1 - cs) / th2;
      a2 = (th - sn) / (th2 * th);
      c2 = (th2 + 2 * cs - 2) / (2 * th2 * th2);
      c3 = (2 * th - 3 * sn + th * cs) / (2 * th2 * th2 * th);
    }
    const Mat3 Ph = hat<double>(phi), Rh = hat<double>(rho), Ph2 = Ph * Ph;
    const Mat3 J = Mat3::Identity() + a1 * Ph + a2 * Ph2;
    const Mat3 PR = Ph * Rh, RP = Rh * Ph, PRP = PR * Ph;
    const Mat3 Q = 0.5 * Rh + a2 * (PR + RP + PRP) + c2 * (Ph * PR + RP * Ph - 3 * PRP) + c3 * (PRP * Ph + Ph * PRP);
    B->topLeftCorner<3, 3>() = -dt * J;
    B->topRightCorner<3, 3>() = -dt * Q;
    B->bottomLeftCorner<3, 3>().setZero();
    B->bottomRightCorner<3, 3>() = -dt * J;
  }
}

// ---------------------------------------------------------------------------------------------------------------
void TangentTerm::evaluate(const PointAt &p, double *res, PointJacobian<kRows> *J)
{
  const double w = p.s.sTangent * p.tf;
  if (J) {
    using Jet = ceres::Jet<double, 3>;
    const Eigen::Matrix<Jet, 3, 1> pj(Jet(p.p.x(), 0), Jet(p.p.y(), 1), Jet(p.p.z(), 2));
    Jet e[2];
    tangentError<Jet>(pj, p.ref, e);
    for (int i = 0; i < 2; ++i) {
      res[i] = w * e[i].a;
      J->row(i) = w * e[i].v.transpose();
    }
  } else {
    double e[2];
    tangentError<double>(p.p, p.ref, e);
    res[0] = w * e[0];
    res[1] = w * e[1];
  }
}

void RangeTerm::evaluate(const PointAt &p, double *res, PointJacobian<kRows> *J)
{
  const double w = p.s.sRange * p.tf;
  res[0] = w * (p.r - p.ref.rStar);
  if (J)
    *J = w * p.n.transpose();
}

namespace {
//! centredHinge() of both sides of lo nz <= a <= hi nz, summed (at most one side is non-zero), with the gradient
//! w.r.t. (a, nz).
double boundHinge(double a, double nz, double lo, double hi, double w, double &da, double &dnz)
{
  double d1, d2;
  const double p1 = vpNMPCInternal::centredHinge(lo * nz - a, w, d1);
  const double p2 = vpNMPCInternal::centredHinge(a - hi * nz, w, d2);
  da = -d1 + d2;
  dnz = lo * d1 - hi * d2;
  return p1 + p2;
}
} // namespace

void ImageBoundTerm::evaluate(const PointAt &p, double *res, PointJacobian<kRows> *J)
{
  // One row for both axes, the norm of the two violations (cost-identical to two rows, at most one axis pair is
  // usually active; each hinge is C1 with zero slope at zero, so the norm is differentiable wherever it is not zero).
  const CameraProblem &s = p.s;
  double dax, dnzx, day, dnzy;
  const double hx = boundHinge(p.n.x(), p.n.z(), s.xMin, s.xMax, s.epsImage, dax, dnzx);
  const double hy = boundHinge(p.n.y(), p.n.z(), s.yMin, s.yMax, s.epsImage, day, dnzy);
  const double h = std::hypot(hx, hy);
  res[0] = s.sImage * h;
  if (J) {
    if (h > 0)
      J->row(0) = (s.sImage / h) *
                  (hx * (dax * p.dn.row(0) + dnzx * p.dn.row(2)) + hy * (day * p.dn.row(1) + dnzy * p.dn.row(2)));
    else
      J->setZero();
  }
}

void DistanceBoundTerm::evaluate(const PointAt &p, double *res, PointJacobian<kRows> *J)
{
  double dg;
  res[0] = p.s.sDist * vpNMPCInternal::centredHinge(p.s.rMin - p.r, p.s.epsDist, dg);
  if (J)
    *J = -p.s.sDist * dg * p.n.transpose();
}

void TwistEffortTerm::evaluate(const CameraProblem &s, const Vec6 &xi, const Vec6 &, double *res)
{
  Eigen::Map<Vec6> r(res);
  r = s.sEffort.cwiseProduct(xi);
}

void TwistChangeTerm::evaluate(const CameraProblem &s, const Vec6 &xi, const Vec6 &xiPrev, double *res)
{
  Eigen::Map<Vec6> r(res);
  r = s.sChange.cwiseProduct(xi - xiPrev);
}

std::array<const char *, kTermSlots> termNames()
{
  return {TangentTerm::kName,       RangeTerm::kName,       ImageBoundTerm::kName,
          DistanceBoundTerm::kName, TwistEffortTerm::kName, TwistChangeTerm::kName};
}

void evaluatePoint(const CameraProblem &s, int k, const PointRef &ref, const Vec3 &pos, double *res,
                   Eigen::Matrix<double, kPointRows, 3> *J)
{
  PointAt p{s, ref, pos, 0, Vec3::Zero(), Mat3::Zero(), k == s.N ? s.terminal : 1.0};
  p.r = std::max(pos.norm(), 1e-12);
  p.n = pos / p.r;
  p.dn = (Mat3::Identity() - p.n * p.n.transpose()) / p.r;
  constexpr auto off = PointTerms::offsets();
  if (J) {
    PointJacobian<2> J2;
    PointJacobian<1> J1;
    TangentTerm::evaluate(p, res + off[0], &J2);
    J->middleRows<2>(off[0]) = J2;
    RangeTerm::evaluate(p, res + off[1], &J1);
    J->middleRows<1>(off[1]) = J1;
    ImageBoundTerm::evaluate(p, res + off[2], &J1);
    J->middleRows<1>(off[2]) = J1;
    DistanceBoundTerm::evaluate(p, res + off[3], &J1);
    J->middleRows<1>(off[3]) = J1;
  } else {
    TangentTerm::evaluate(p, res + off[0], nullptr);
    RangeTerm::evaluate(p, res + off[1], nullptr);
    ImageBoundTerm::evaluate(p, res + off[2], nullptr);
    DistanceBoundTerm::evaluate(p, res + off[3], nullptr);
  }
}

// ---------------------------------------------------------------------------------------------------------------
void prepareInputFactor(CameraProblem &s)
{
  const int N = s.N;
  s.inDiag.assign(static_cast<size_t>(6 * N), 0.0);
  s.inOff.assign(static_cast<size_t>(6 * N), 0.0);
  for (int j = 0; j < 6; ++j) {
    // H = tridiag(-c, a + c (+ c below the last stage), -c), a = sEffort^2, c = sChange^2; H = L L^T.
    const double a = s.sEffort[j] * s.sEffort[j], c = s.sChange[j] * s.sChange[j];
    double prevOff = 0;
    for (int k = 0; k < N; ++k) {
      const double h = a + c + (k + 1 < N ? c : 0.0);
      const double l = std::sqrt(std::max(h - prevOff * prevOff, 1e-300));
      s.inDiag[static_cast<size_t>(6 * k + j)] = l;
      prevOff = k + 1 < N ? -c / l : 0.0;
      s.inOff[static_cast<size_t>(6 * k + j)] = prevOff;
    }
  }
}

void pointSolverRows(const CameraProblem &s, int k, const PointRef &ref, const Vec3 &p, double *r,
                     Eigen::Matrix<double, kSolverPointRows, 6> *G)
{
  constexpr auto off = PointTerms::offsets();
  double pr[kPointRows];
  Eigen::Matrix<double, kPointRows, 3> Jp;
  evaluatePoint(s, k, ref, p, pr, G ? &Jp : nullptr);
  r[0] = pr[off[0]];
  r[1] = pr[off[0] + 1];
  r[2] = pr[off[1]];
  const double img = pr[off[2]], dist = pr[off[3]], con = std::hypot(img, dist);
  r[3] = con;
  if (G) {
    Eigen::Matrix<double, kSolverPointRows, 3> Js;
    Js.topRows<2>() = Jp.middleRows<2>(off[0]);
    Js.row(2) = Jp.row(off[1]);
    if (con > 0)
      Js.row(3) = (img * Jp.row(off[2]) + dist * Jp.row(off[3])) / con;
    else
      Js.row(3).setZero();
    // d p / d d = [I, -[p]x]
    G->leftCols<3>() = Js;
    G->rightCols<3>().noalias() = -Js * hat<double>(p);
  }
}

void inputSolverRows(const CameraProblem &s, int k, const double *U, Vec6 &d, double *res)
{
  // Row of axis j: l_kk x_k + l_(k+1)k x_(k+1) - d_k.
  const int N = s.N;
  for (int j = 0; j < 6; ++j) {
    const size_t q = static_cast<size_t>(6 * k + j);
    const double c = s.sChange[j] * s.sChange[j];
    d[j] = k == 0 ? c * s.xiPrev[j] / s.inDiag[q] : -s.inOff[q - 6] * d[j] / s.inDiag[q];
    double v = s.inDiag[q] * U[q] - d[j];
    if (k + 1 < N)
      v += s.inOff[q] * U[q + 6];
    res[j] = v;
  }
}

CameraHorizonCost::CameraHorizonCost(const CameraProblem *s) : m_s(s)
{
  set_num_residuals(stageRows(s->M()) * s->N);
  mutable_parameter_block_sizes()->push_back(6 * s->N);
  m_S.setZero(6, 6 * s->N);
  m_Stmp.setZero(6, 6 * s->N);
}

bool CameraHorizonCost::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
  const CameraProblem &s = *m_s;
  const int N = s.N, M = s.M(), nU = 6 * N, rows = stageRows(M);
  const double *U = parameters[0];
  const bool jac = jacobians != nullptr && jacobians[0] != nullptr;
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMat> J(jac ? jacobians[0] : nullptr, jac ? rows * N : 0, jac ? nU : 0);
  if (jac)
    J.setZero();

  Mat6 A, B;
  Eigen::Matrix<double, kSolverPointRows, 6> G;
  Vec6 d = Vec6::Zero(); // L d = b per axis, forward substitution along the stages
  rolloutPoses(
      s, U,
      [&](int) {
        return jac ? PoseStepJacobian{&A, &B} : PoseStepJacobian{};
      },
      [&](int k, const Pose &T) {
        if (jac) {
          if (k > 0) {
            m_Stmp.leftCols(6 * k).noalias() = A * m_S.leftCols(6 * k);
            m_S.leftCols(6 * k) = m_Stmp.leftCols(6 * k);
          }
          m_S.middleCols<6>(6 * k) = B;
        }
        const int row0 = rows * k, nc = 6 * (k + 1);
        for (int i = 0; i < M; ++i) {
          const PointRef &ref = s.points[static_cast<size_t>(i)];
          pointSolverRows(s, k + 1, ref, T.apply(ref.p0), residuals + row0 + kSolverPointRows * i, jac ? &G : nullptr);
          if (jac)
            J.block(row0 + kSolverPointRows * i, 0, kSolverPointRows, nc).noalias() = G * m_S.leftCols(nc);
        }
        const int rIn = row0 + kSolverPointRows * M;
        inputSolverRows(s, k, U, d, residuals + rIn);
        if (jac)
          for (int j = 0; j < 6; ++j) {
            const size_t q = static_cast<size_t>(6 * k + j);
            J(rIn + j, 6 * k + j) = s.inDiag[q];
            if (k + 1 < N)
              J(rIn + j, 6 * (k + 1) + j) = s.inOff[q];
          }
      });
  for (int i = 0; i < rows * N; ++i)
    if (!std::isfinite(residuals[i]))
      return false;
  return true;
}

// ---------------------------------------------------------------------------------------------------------------
void CameraOcpSolver::setup(const CameraProblem &s, const CameraSolverOptions &so)
{
  const Vec6 &xiMax = s.xiMax;
  const bool rebuild = m_builtN != s.N || m_builtM != s.M();
  m_s = s;
  prepareInputFactor(m_s);
  if (rebuild) {
    m_problem.reset();
    m_cost.reset();
    m_U.assign(static_cast<size_t>(6 * s.N), 0.0);
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    m_problem = std::make_unique<ceres::Problem>(po);
    m_cost = std::make_unique<CameraHorizonCost>(&m_s);
    m_problem->AddResidualBlock(m_cost.get(), nullptr, m_U.data());
    m_res.assign(static_cast<size_t>(kPointRows * s.M() + kInputRows), 0.0);
    m_builtN = s.N;
    m_builtM = s.M();
  }
  for (int k = 0; k < s.N; ++k)
    for (int j = 0; j < 6; ++j) {
      double &u = m_U[static_cast<size_t>(6 * k + j)];
      u = std::clamp(u, -xiMax[j], xiMax[j]); // a warm start inside the (possibly new) bounds
      m_problem->SetParameterLowerBound(m_U.data(), 6 * k + j, -xiMax[j]);
      m_problem->SetParameterUpperBound(m_U.data(), 6 * k + j, xiMax[j]);
    }
  ceres::Solver::Options &o = m_options;
  // A relative cost change of 1e-4 ends the solve (as vpServoNMPC's single shooting): with 1e-6 the warm-started
  // solve took 2.8 instead of 1.0 iterations on average for the same closed-loop flights (iterations to converge,
  // retreat and image-bound margin unchanged on the 150 and 180 degree rotations and the lateral offset).
  vpNMPCInternal::setHorizonSolverOptions(o, so.maxIterations, so.maxTime);
  o.gradient_tolerance = 1e-10;
  o.parameter_tolerance = 1e-8;
  // The same iteration for the stage-wise solve.
  if (m_lm.horizon() != s.N)
    m_lm.resize(s.N);
  m_structuredSolve = so.structuredSolve;
  vpNMPCInternal::setStagewiseLMOptions(o, m_lmOptions);
}

CameraSolveReport CameraOcpSolver::solve()
{
  if (m_structuredSolve) {
    const vpNMPCLevenbergMarquardt::StagewiseLMSummary ls = m_lm.solve(m_s, m_U.data(), m_lmOptions);
    CameraSolveReport rep;
    vpNMPCLevenbergMarquardt::copySummary(ls, rep);
    rep.converged = ls.termination == vpNMPCLevenbergMarquardt::StagewiseLMTermination::Convergence;
    return rep;
  }
  ceres::Solver::Summary sum;
  ceres::Solve(m_options, m_problem.get(), &sum);
  CameraSolveReport rep;
  vpNMPCInternal::copyCeresSummary(sum, rep);
  rep.converged = sum.termination_type == ceres::CONVERGENCE;
  rep.iterations = std::max(0, static_cast<int>(sum.iterations.size()) - 1);
  return rep;
}

void CameraOcpSolver::shiftPlan()
{
  if (m_U.size() > 6)
    std::copy(m_U.begin() + 6, m_U.end(), m_U.begin());
}

void CameraOcpSolver::resetPlan()
{
  std::fill(m_U.begin(), m_U.end(), 0.0);
}

void CameraOcpSolver::rollout(const std::vector<double> &U, std::vector<Pose> &T) const
{
  T.resize(static_cast<size_t>(m_s.N + 1));
  T[0] = Pose();
  rolloutPoses(
      m_s, U.data(), [](int) { return PoseStepJacobian{}; },
      [&](int k, const Pose &Tk) { T[static_cast<size_t>(k + 1)] = Tk; });
}

double CameraOcpSolver::cost(const std::vector<double> &U, double *termCost) const
{
  const int M = m_s.M();
  m_res.resize(static_cast<size_t>(kPointRows * M + kInputRows));
  if (termCost)
    std::fill(termCost, termCost + kTermSlots, 0.0);
  constexpr auto offP = PointTerms::offsets();
  constexpr auto offIn = InputTerms::offsets();
  const std::array<int, PointTerms::kCount> rowsP = {TangentTerm::kRows, RangeTerm::kRows, ImageBoundTerm::kRows,
                                                     DistanceBoundTerm::kRows};
  double sum = 0;
  rolloutPoses(
      m_s, U.data(), [](int) { return PoseStepJacobian{}; },
      [&](int k, const Pose &T) {
        const Eigen::Map<const Vec6> xi(U.data() + 6 * k);
        for (int i = 0; i < M; ++i) {
          const PointRef &ref = m_s.points[static_cast<size_t>(i)];
          double *r = m_res.data() + kPointRows * i;
          evaluatePoint(m_s, k + 1, ref, T.apply(ref.p0), r, nullptr);
          if (termCost)
            for (int t = 0; t < PointTerms::kCount; ++t)
              for (int j = 0; j < rowsP[static_cast<size_t>(t)]; ++j)
                termCost[t] += 0.5 * r[offP[static_cast<size_t>(t)] + j] * r[offP[static_cast<size_t>(t)] + j];
        }
        const Vec6 xiPrev = k == 0 ? m_s.xiPrev : Vec6(Eigen::Map<const Vec6>(U.data() + 6 * (k - 1)));
        double *rin = m_res.data() + kPointRows * M;
        TwistEffortTerm::evaluate(m_s, xi, xiPrev, rin + offIn[0]);
        TwistChangeTerm::evaluate(m_s, xi, xiPrev, rin + offIn[1]);
        if (termCost)
          for (int j = 0; j < 6; ++j) {
            termCost[PointTerms::kCount] += 0.5 * rin[offIn[0] + j] * rin[offIn[0] + j];
            termCost[PointTerms::kCount + 1] += 0.5 * rin[offIn[1] + j] * rin[offIn[1] + j];
          }
        for (double v : m_res)
          sum += v * v;
      });
  return std::isfinite(sum) ? 0.5 * sum : std::numeric_limits<double>::infinity();
}

} // namespace vpNMPCCameraInternal
