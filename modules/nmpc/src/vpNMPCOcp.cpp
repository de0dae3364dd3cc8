#include "vpNMPCOcp.h"
#include "vpNMPCMultipleShooting.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace vpNMPCInternal {
namespace {
using RowJ = Eigen::Matrix<double, 1, 3>;

// Smooth one-sided penalty phi(g) = (g + sqrt(g^2 + eps^2)) / 2 ~ max(0, g): C-infinity, with a small slope
// inside the feasible side so the Gauss-Newton model "sees" a constraint before it is crossed (with a plain hinge the
// linearised model is blind to inactive constraints, and LM wasted its iterations on rejected steps).
inline double smoothHinge(double g, double eps, double &dg)
{
  const double s = std::sqrt(g * g + eps * eps);
  dg = 0.5 * (1 + g / s);
  return 0.5 * (g + s);
}

// C1 hinge: 0 for g <= 0, g^2 / (2 eps) on [0, eps], g - eps/2 beyond. Exactly zero on the feasible side, unlike
// smoothHinge(), whose eps^2 / (4 |g|) tail would leak into the cost when multiplied by a very large weight.
inline double c1Hinge(double g, double eps, double &dg)
{
  if (g <= 0) {
    dg = 0;
    return 0;
  }
  if (g < eps) {
    dg = g / eps;
    return 0.5 * g * g / eps;
  }
  dg = 1;
  return g - 0.5 * eps;
}

// Compact-support smooth max(0, g): 0 for g <= -a, (g + a)^2 / (4 a) on [-a, a], g beyond a (the C1 hinge centred
// on the bound). Used for the TTC row: smoothHinge()'s tail (eps^2 / (4 |g|)) never vanishes, so with a width wide
// enough to stop the on/off chattering between control steps (~0.15 m/s) it leaked into the hover equilibrium
// (final range error 3.5 cm); this one ramps in over 2a around the bound and is exactly zero well inside it.
inline double centredHinge(double g, double a, double &dg)
{
  return c1Hinge(g + a, 2 * a, dg);
}

// Penalty of a pair of one-sided bounds lo*nz <= a <= hi*nz (division-free image bound, doc/design.md),
// with its gradient w.r.t. (a, nz).
inline double pairHinge(double a, double nz, double lo, double hi, double eps, double &da, double &dnz)
{
  double d1, d2;
  const double p1 = smoothHinge(lo * nz - a, eps, d1), p2 = smoothHinge(a - hi * nz, eps, d2);
  da = -d1 + d2;
  dnz = lo * d1 - hi * d2;
  return p1 + p2;
}

// Bearing in the roll/pitch-free (yaw-only) virtual camera, from the state.
Vec3 virtualBearing(const ModelParams &p, const Mat3 &R, const Vec3 &rho)
{
  const Vec3 rhoCam = rho - R * p.p_BC;
  const Vec3 h = R.col(0);
  const double psi = std::atan2(h.y(), h.x());
  const Mat3 Rz = Eigen::AngleAxisd(psi, Vec3::UnitZ()).toRotationMatrix();
  return p.R_BC.transpose() * (Rz.transpose() * rhoCam).normalized();
}

double virtualVisibility(const OcpSettings &s, const Mat3 &R, const Vec3 &rho, int axis)
{
  const Vec3 n = virtualBearing(s.model, R, rho);
  double da, dnz;
  return axis == 0 ? pairHinge(n.x(), n.z(), s.xMin, s.xMax, s.epsVis, da, dnz)
                   : pairHinge(n.y(), n.z(), s.yMin, s.yMax, s.epsVis, da, dnz);
}
} // namespace

void stageStep(const OcpSettings &s, int k, const State &x, const Vec4 &u, State &xn, StepJacobian *J)
{
  if (s.targetStep.empty())
    step(s.model, x, u, xn, J);
  else
    step(s.model, x, u, s.targetStep[static_cast<size_t>(k)], xn, J);
}

void stageResiduals(const OcpSettings &s, int k, const State &x, const Vec4 &u, double *res,
                    Eigen::Matrix<double, kStateRows, 9> *G, Eigen::Matrix<double, kStateRows, 4> *H)
{
  const Vec3 w = u.tail<3>();
  const ModelParams &p = s.model;
  const double tf = (k == s.N) ? s.terminal : 1.0;
  const Vec3 &pRef = s.pRef[static_cast<size_t>(k - 1)];
  const Mat3 RT = x.R.transpose();
  const Mat3 RcT = p.R_BC.transpose();
  const Vec3 bodyRho = RT * x.rho;
  const Vec3 pC = RcT * (bodyRho - p.p_BC);
  const double rRaw = pC.norm();
  const bool degenerate = !(rRaw > 1e-12); // a plan through the target: keep everything finite
  const double r = degenerate ? 1e-12 : rRaw;
  const Vec3 n = degenerate ? Vec3::UnitZ() : Vec3(pC / r);
  const Vec3 vRel = x.v - s.targetVelocity(k);

  // Position (attitude-compensated relative position) and velocity relative to the target.
  for (int i = 0; i < 3; ++i) {
    res[i] = tf * s.sPos[i] * (x.rho[i] - pRef[i]);
    res[3 + i] = tf * s.sVel[i] * (vRel[i] - s.vRef[i]);
  }
  // Tilt, yaw-free: sqrt(2) z_xy / sqrt(1 + z_z), z = R e_z, whose norm is 2 sin(tilt/2) ~ tilt. Monotonic up to
  // upside down: the plain z_xy (norm sin(tilt)) would make an inverted vehicle a zero-cost attitude.
  // With a tilt reference the same measure is taken in the reference frame (zT = R_ref^T zB).
  const Vec3 zB = x.R.col(2);
  const bool tiltRef = !s.tiltRefT.empty();
  const Vec3 zT = tiltRef ? Vec3(s.tiltRefT[static_cast<size_t>(k - 1)] * zB) : zB;
  const double onePlusZ = std::max(1.0 + zT.z(), 1e-6);
  const double tiltScale = s.sTilt * std::sqrt(2.0 / onePlusZ);
  res[6] = tiltScale * zT.x();
  res[7] = tiltScale * zT.y();
  // Perception: n_x / h(n_z) with h a smooth positive max(n_z, delta): equals n_x/n_z in front of the camera and
  // stays bounded (|.| <= 1/h) when n_z -> 0 or < 0.
  const double d2 = 4 * s.percDelta * s.percDelta;
  const double sq = std::sqrt(n.z() * n.z() + d2);
  const double h = 0.5 * (n.z() + sq), dh = 0.5 * (1 + n.z() / sq);
  res[8] = s.sPerc * n.x() / h;
  // Visibility.
  double dax = 0, dnzx = 0, day = 0, dnzy = 0;
  res[9] = res[10] = 0;
  if (s.visibility == Visibility::Actual) {
    res[9] = s.sVis * pairHinge(n.x(), n.z(), s.xMin, s.xMax, s.epsVis, dax, dnzx);
    res[10] = s.sVis * pairHinge(n.y(), n.z(), s.yMin, s.yMax, s.epsVis, day, dnzy);
  } else if (s.visibility == Visibility::Virtual) {
    res[9] = s.sVis * virtualVisibility(s, x.R, x.rho, 0);
    res[10] = s.sVis * virtualVisibility(s, x.R, x.rho, 1);
  }
  // Closing-speed (TTC) or distance constraint.
  Vec3 vC = Vec3::Zero();
  double dC = 0;
  const bool activeC = s.constraint != Constraint::None;
  res[11] = 0;
  if (s.constraint == Constraint::Ttc) {
    vC = RcT * (RT * vRel + w.cross(p.p_BC));
    res[11] = s.sTtc * centredHinge(n.dot(vC) - r / s.tcMin, s.epsTtc, dC); // -rdot - r/tc, rdot = -n^T v_C
  } else if (s.constraint == Constraint::Distance) {
    res[11] = s.sDist * smoothHinge(s.rMin - r, s.epsDist, dC);
  }

  // Tilt limit, soft: phi(tilt - tiltMax) on the tilt ANGLE, tilt = atan2(|z_xy|, z_z). Its gradient w.r.t. the
  // attitude has unit norm at every tilt (the 2 sin(tilt/2) term above flattens out towards 180 deg, and any function
  // of z_z alone has zero gradient when upside down), so an over-tilted plan is always pushed back towards level.
  // Weighted far above the bounded visibility penalty: keeping the target in view never justifies a flip.
  const double sXY = std::hypot(zB.x(), zB.y());
  const double tilt = std::atan2(sXY, zB.z());
  double dTiltLim = 0;
  res[kTiltLimitRow] = s.sTiltLimit * c1Hinge(tilt - s.tiltMax, s.epsTilt, dTiltLim);

  if (!G)
    return;
  G->setZero();
  H->setZero();
  {
    // d tilt / d zB = (z_z e, -|z_xy|) with e = z_xy/|z_xy|; at exactly level or inverted e is undefined: take e_x
    // so the gradient stays non-zero (any horizontal direction is a descent direction there).
    const Eigen::Vector2d e = sXY > 1e-9 ? Eigen::Vector2d(zB.x() / sXY, zB.y() / sXY) : Eigen::Vector2d(1.0, 0.0);
    const RowJ dTiltdz(zB.z() * e.x(), zB.z() * e.y(), -sXY);
    const RowJ dTiltdth = dTiltdz * (-x.R * skew(Vec3::UnitZ()));
    const RowJ row = s.sTiltLimit * dTiltLim * dTiltdth;
    (*G)(kTiltLimitRow, 3) = row(0);
    (*G)(kTiltLimitRow, 4) = row(1);
    (*G)(kTiltLimitRow, 5) = row(2);
  }
  // d pC / d(dtheta, rho), then bearing and range.
  Eigen::Matrix<double, 3, 6> dpC;
  dpC.leftCols<3>() = RcT * skew(bodyRho);
  dpC.rightCols<3>() = RcT * RT;
  const Mat3 dndp = (Mat3::Identity() - n * n.transpose()) / r;
  const Eigen::Matrix<double, 3, 6> dn = dndp * dpC;
  const Eigen::Matrix<double, 1, 6> dr = n.transpose() * dpC;

  for (int i = 0; i < 3; ++i) {
    (*G)(i, 6 + i) = tf * s.sPos[i];
    (*G)(3 + i, i) = tf * s.sVel[i];
  }
  const Mat3 dzB = -x.R * skew(Vec3::UnitZ());
  Eigen::Matrix<double, 2, 3> dTilt = Eigen::Matrix<double, 2, 3>::Zero();
  dTilt(0, 0) = dTilt(1, 1) = tiltScale;
  dTilt(0, 2) = -0.5 * tiltScale * zT.x() / onePlusZ;
  dTilt(1, 2) = -0.5 * tiltScale * zT.y() / onePlusZ;
  if (tiltRef)
    G->block<2, 3>(6, 3) = dTilt * (s.tiltRefT[static_cast<size_t>(k - 1)] * dzB);
  else
    G->block<2, 3>(6, 3) = dTilt * dzB;
  const RowJ dPerc(1.0 / h, 0.0, -n.x() * dh / (h * h));
  G->block<1, 6>(8, 3) = s.sPerc * dPerc * dn;
  if (s.visibility == Visibility::Actual) {
    G->block<1, 6>(9, 3) = s.sVis * (dax * dn.row(0) + dnzx * dn.row(2));
    G->block<1, 6>(10, 3) = s.sVis * (day * dn.row(1) + dnzy * dn.row(2));
  } else if (s.visibility == Visibility::Virtual) {
    // Ablation variant only: central differences on (dtheta, rho).
    const double eps = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Vec3 e = Vec3::Zero();
      e[j % 3] = eps;
      Mat3 Rp = x.R, Rm = x.R;
      Vec3 rp = x.rho, rm = x.rho;
      if (j < 3) {
        Rp = x.R * expSO3(e);
        Rm = x.R * expSO3(-e);
      } else {
        rp += e;
        rm -= e;
      }
      for (int a = 0; a < 2; ++a)
        (*G)(9 + a, 3 + j) = s.sVis * (virtualVisibility(s, Rp, rp, a) - virtualVisibility(s, Rm, rm, a)) / (2 * eps);
    }
  }
  if (activeC && s.constraint == Constraint::Ttc) {
    // g = n^T vC - r/tc; vC = Rc^T (R^T vRel + w x p_BC)
    const RowJ nT = n.transpose();
    const double f = s.sTtc * dC;
    G->block<1, 3>(11, 0) = f * nT * RcT * RT;
    Eigen::Matrix<double, 1, 6> dg = vC.transpose() * dn - dr / s.tcMin;
    dg.leftCols<3>() += nT * RcT * skew(RT * vRel);
    G->block<1, 6>(11, 3) += f * dg;
    H->block<1, 3>(11, 1) = f * nT * RcT * (-skew(p.p_BC));
  } else if (activeC && s.constraint == Constraint::Distance) {
    G->block<1, 6>(11, 3) = -s.sDist * dC * dr;
  }
}

Vec4 inputWeights(const OcpSettings &s)
{
  return Vec4(s.sThrust, s.sRate[0], s.sRate[1], s.sRate[2]);
}

void inputResiduals(const OcpSettings &s, int k, const Vec4 &u, double *res)
{
  Eigen::Map<Vec4> out(res);
  const double c = s.thrustRef.empty() ? s.cHover : s.thrustRef[static_cast<size_t>(k - 1)];
  out = inputWeights(s).cwiseProduct(u - Vec4(c, 0, 0, 0));
}

HorizonCost::HorizonCost(const OcpSettings *s, const State *x0) : m_s(s), m_x0(x0)
{
  set_num_residuals(kStageRows * s->N);
  mutable_parameter_block_sizes()->push_back(4 * s->N);
  m_S.setZero(9, 4 * s->N);
  m_Stmp.setZero(9, 4 * s->N);
}

bool HorizonCost::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
  const OcpSettings &s = *m_s;
  const int N = s.N, nU = 4 * N;
  const double *U = parameters[0];
  const bool jac = jacobians != nullptr && jacobians[0] != nullptr;
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMat> J(jac ? jacobians[0] : nullptr, jac ? kStageRows * N : 0, jac ? nU : 0);

  State x = *m_x0, xn;
  StepJacobian SJ;
  Eigen::Matrix<double, kStateRows, 9> G;
  Eigen::Matrix<double, kStateRows, 4> H;
  for (int k = 0; k < N; ++k) {
    const Eigen::Map<const Vec4> u(U + 4 * k);
    stageStep(s, k, x, u, xn, jac ? &SJ : nullptr);
    if (jac) {
      // Block-lower-triangular sensitivities: S_{k+1} = A_k S_k (columns of u_0..u_{k-1}) and B_k for u_k.
      if (k > 0) {
        m_Stmp.leftCols(4 * k).noalias() = SJ.A * m_S.leftCols(4 * k);
        m_S.leftCols(4 * k) = m_Stmp.leftCols(4 * k);
      }
      m_S.middleCols<4>(4 * k) = SJ.B;
    }
    x = xn;
    double *res = residuals + kStageRows * k;
    stageResiduals(s, k + 1, x, u, res, jac ? &G : nullptr, jac ? &H : nullptr);
    inputResiduals(s, k + 1, u, res + kStateRows);
    if (jac) {
      const int row = kStageRows * k, nc = 4 * (k + 1);
      J.block(row, 0, kStateRows, nc).noalias() = G * m_S.leftCols(nc);
      J.block(row, 4 * k, kStateRows, 4) += H;
      J.block(row + kStateRows, 0, 4, nc).setZero();
      J.block<4, 4>(row + kStateRows, 4 * k) = inputWeights(s).asDiagonal();
      if (nc < nU)
        J.block(row, nc, kStageRows, nU - nc).setZero();
    }
  }
  for (int i = 0; i < kStageRows * N; ++i)
    if (!std::isfinite(residuals[i]))
      return false;
  return true;
}

void OcpSolver::build()
{
  const int N = m_s.N;
  m_problem.reset();
  m_cost.reset();
  m_stageCosts.clear();
  m_statesValid = false;
  m_U.assign(static_cast<size_t>(4 * N), 0.0);
  for (int k = 0; k < N; ++k)
    m_U[static_cast<size_t>(4 * k)] = m_s.cHover;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP; // owned here, reused across solves
  po.enable_fast_removal = false;
  m_problem = std::make_unique<ceres::Problem>(po);
  if (!m_s.multipleShooting) {
    m_cost = std::make_unique<HorizonCost>(&m_s, &m_x0);
    m_problem->AddResidualBlock(m_cost.get(), nullptr, m_U.data());
  } else {
    m_xbar.assign(static_cast<size_t>(N + 1), State());
    m_D.assign(static_cast<size_t>(9 * N), 0.0);
    m_targetPosStates.assign(static_cast<size_t>(N + 1), Vec3::Zero());
    m_targetPosNew.assign(static_cast<size_t>(N + 1), Vec3::Zero());
    for (int k = 1; k <= N; ++k) {
      m_stageCosts.push_back(std::make_unique<ShootingStageCost>(&m_s, k, &m_x0, &m_xbar));
      double *u = m_U.data() + 4 * (k - 1), *d = m_D.data() + 9 * (k - 1);
      if (k == 1)
        m_problem->AddResidualBlock(m_stageCosts.back().get(), nullptr, u, d);
      else
        m_problem->AddResidualBlock(m_stageCosts.back().get(), nullptr, d - 9, u, d);
    }
  }
  m_builtN = N;
  m_builtMultiple = m_s.multipleShooting;
}

void OcpSolver::setup(const OcpSettings &s, const Vec4 &uMin, const Vec4 &uMax, int maxIterations, double maxTime)
{
  m_s = s;
  if (m_builtN != s.N || m_builtMultiple != s.multipleShooting)
    build();
  for (int k = 0; k < s.N; ++k) {
    double *u = m_U.data() + (m_s.multipleShooting ? 4 * k : 0);
    const int off = m_s.multipleShooting ? 0 : 4 * k;
    for (int i = 0; i < 4; ++i) {
      m_problem->SetParameterLowerBound(u, off + i, uMin[i]);
      m_problem->SetParameterUpperBound(u, off + i, uMax[i]);
    }
  }
  ceres::Solver::Options &o = m_options;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  if (m_s.multipleShooting) {
    o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    o.sparse_linear_algebra_library_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)
                                               ? ceres::EIGEN_SPARSE
                                               : ceres::SUITE_SPARSE;
  } else {
    o.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    o.dense_linear_algebra_library_type = ceres::EIGEN;
  }
  o.num_threads = 1;
  o.max_num_iterations = maxIterations;
  o.max_solver_time_in_seconds = maxTime;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.function_tolerance = 1e-4;
  o.gradient_tolerance = 1e-8;
  o.parameter_tolerance = 1e-6;
  o.initial_trust_region_radius = 1e3;
  o.jacobi_scaling = true;
  if (m_s.multipleShooting) {
    // Plain Levenberg damping (D = I, no column scaling) for multiple shooting. The state columns are dominated by
    // the stiff continuity rows, so Marquardt's diag(J^T J) damping and Jacobi scaling both damp (and squash) the
    // one direction that matters, controls and states moving together along the dynamics; with them the first step
    // from hover was often tiny and Ceres stopped on the function tolerance, never leaving hover (measured in the
    // runner's stationary scenario). With D = I the radius bounds the step in the variables' own units.
    o.jacobi_scaling = false;
    o.min_lm_diagonal = 1.0;
    o.max_lm_diagonal = 1.0;
    // The continuity rows dominate the cost far from a solution, so a relative cost change of 1e-4 is not a sign of
    // convergence there: with it, the first solve from hover could stop after one short step and stay at hover
    // (measured with continuityWeight >= 3e5; at 1e4 it also cost visibility margin in the closed loop).
    o.function_tolerance = 1e-6;
  }
}

SolveReport OcpSolver::solve(const State &x0)
{
  m_x0 = x0;
  if (m_s.multipleShooting) {
    if (!m_statesValid) {
      // No previous states: start from the rollout of the warm-start controls (zero defects).
      rollout(x0, m_U, m_xbar);
    } else {
      // The target motion enters the model only through rho_{k+1} = rho_k + dpT_k - dt v_k + ..., so a new prediction
      // moves the states of the same controls by the change of the target's displacement D_k from stage 0: applied,
      // the warm start stays consistent (without it a jumpy estimate left continuity defects of 1-2.6 and the
      // Monte-Carlo flights lost the target).
      targetPositions(m_targetPosNew);
      for (int k = 1; k <= m_s.N; ++k)
        m_xbar[static_cast<size_t>(k)].rho += m_targetPosNew[static_cast<size_t>(k)] - m_targetPosStates[static_cast<size_t>(k)];
    }
    targetPositions(m_targetPosStates);
    m_xbar[0] = x0;
    std::fill(m_D.begin(), m_D.end(), 0.0);
    // Of the two starting points, kept states or the rollout of the same controls, take the cheaper. The kept states
    // are the better start while the plan stays valid; when the measurements jump (noise, latency, a wild target
    // velocity estimate) their continuity defects can make them far worse (measured in the Monte-Carlo campaign:
    // defects of 5 m/s and a warm-start cost 1000x the rollout's, ending in a lost target).
    if (m_statesValid) {
      const double kept = liftedCost();
      const double rolled = cost(x0, m_U);
      if (rolled < kept)
        rollout(x0, m_U, m_xbar);
    }
  }
  ceres::Solver::Summary sum;
  ceres::Solve(m_options, m_problem.get(), &sum);

  SolveReport rep;
  rep.usable = sum.IsSolutionUsable();
  rep.iterations = static_cast<int>(sum.iterations.size()) - 1;
  rep.initialCost = sum.initial_cost;
  rep.finalCost = sum.final_cost;
  rep.totalTime = sum.total_time_in_seconds;
  rep.preprocessorTime = sum.preprocessor_time_in_seconds;
  rep.jacobianTime = sum.jacobian_evaluation_time_in_seconds;
  rep.residualTime = sum.residual_evaluation_time_in_seconds;
  rep.linearSolverTime = sum.linear_solver_time_in_seconds;
  rep.termination = ceres::TerminationTypeToString(sum.termination_type);
  if (m_s.multipleShooting) {
    // Keep the solved states (x = xbar [+] d) as the next warm start.
    for (int k = 1; k <= m_s.N; ++k)
      m_xbar[static_cast<size_t>(k)] = boxplus(m_xbar[static_cast<size_t>(k)],
                                               Eigen::Map<const Eigen::Matrix<double, 9, 1>>(m_D.data() + 9 * (k - 1)));
    std::fill(m_D.begin(), m_D.end(), 0.0);
    rep.maxDefect = maxContinuityDefect();
    m_statesValid = rep.usable;
  }
  rep.message = sum.message;
  return rep;
}

double OcpSolver::liftedCost() const
{
  double c = 0;
  std::array<double, kShootingRows> r;
  for (size_t k = 0; k < m_stageCosts.size(); ++k) {
    const double *u = m_U.data() + 4 * k, *d = m_D.data() + 9 * k;
    const double *pFirst[2] = {u, d}, *pNext[3] = {d - 9, u, d};
    if (!m_stageCosts[k]->Evaluate(k == 0 ? pFirst : pNext, r.data(), nullptr))
      return std::numeric_limits<double>::infinity();
    for (double v : r)
      c += 0.5 * v * v;
  }
  return c;
}

void OcpSolver::setControls(const Vec4 &u)
{
  for (size_t k = 0; k < m_U.size() / 4; ++k)
    Eigen::Map<Vec4>(m_U.data() + 4 * k) = u;
  m_statesValid = false;
}

void OcpSolver::setControls(const std::vector<double> &U)
{
  m_U = U;
  m_statesValid = false;
}

void OcpSolver::shiftPlan()
{
  if (m_U.size() > 4)
    std::copy(m_U.begin() + 4, m_U.end(), m_U.begin());
  if (!m_s.multipleShooting || !m_statesValid)
    return;
  const int N = m_s.N;
  const Vec3 origin = m_targetPosStates[1]; // stage 1 becomes stage 0
  for (int k = 1; k < N; ++k) {
    m_xbar[static_cast<size_t>(k)] = m_xbar[static_cast<size_t>(k + 1)];
    m_targetPosStates[static_cast<size_t>(k)] = m_targetPosStates[static_cast<size_t>(k + 1)] - origin;
  }
  // The new last stage: the model from the (shifted) last state with the repeated last control.
  State last;
  stageStep(m_s, N - 1, m_xbar[static_cast<size_t>(N - 1)], Eigen::Map<const Vec4>(m_U.data() + 4 * (N - 1)), last);
  m_xbar[static_cast<size_t>(N)] = last;
  m_targetPosStates[static_cast<size_t>(N)] = m_targetPosStates[static_cast<size_t>(N - 1)] + m_s.targetStepAt(N - 1);
}

void OcpSolver::targetPositions(std::vector<Vec3> &out) const
{
  out.resize(static_cast<size_t>(m_s.N + 1));
  out[0].setZero();
  for (int k = 0; k < m_s.N; ++k)
    out[static_cast<size_t>(k + 1)] = out[static_cast<size_t>(k)] + m_s.targetStepAt(k);
}

double OcpSolver::maxContinuityDefect() const
{
  double worst = 0;
  State f;
  for (int k = 1; k <= m_s.N; ++k) {
    stageStep(m_s, k - 1, m_xbar[static_cast<size_t>(k - 1)], Eigen::Map<const Vec4>(m_U.data() + 4 * (k - 1)), f);
    worst = std::max(worst, boxminus(m_xbar[static_cast<size_t>(k)], f).lpNorm<Eigen::Infinity>());
  }
  return worst;
}

void OcpSolver::rollout(const State &x0, const std::vector<double> &U, std::vector<State> &states) const
{
  states.resize(static_cast<size_t>(m_s.N + 1));
  states[0] = x0;
  for (int k = 0; k < m_s.N; ++k)
    stageStep(m_s, k, states[static_cast<size_t>(k)], Eigen::Map<const Vec4>(U.data() + 4 * k),
              states[static_cast<size_t>(k + 1)]);
}

double OcpSolver::cost(const State &x0, const std::vector<double> &U) const
{
  // The residuals of HorizonCost::Evaluate() without its Jacobian buffers: called every multiple-shooting step.
  State x = x0, xn;
  std::array<double, kStageRows> r;
  double sum = 0;
  for (int k = 0; k < m_s.N; ++k) {
    const Eigen::Map<const Vec4> u(U.data() + 4 * k);
    stageStep(m_s, k, x, u, xn);
    x = xn;
    stageResiduals(m_s, k + 1, x, u, r.data(), nullptr, nullptr);
    inputResiduals(m_s, k + 1, u, r.data() + kStateRows);
    for (double v : r)
      sum += v * v;
  }
  return std::isfinite(sum) ? 0.5 * sum : std::numeric_limits<double>::infinity();
}

} // namespace vpNMPCInternal
