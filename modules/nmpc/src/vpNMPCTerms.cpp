#include "vpNMPCTerms.h"
#include "vpNMPCProblem.h"

#include <utility>

namespace vpNMPCInternal {
namespace {
using RowJ = Eigen::Matrix<double, 1, 3>;

// Bearing in the roll/pitch-free (yaw-only) virtual camera, from the state.
Vec3 virtualBearing(const ModelParams &p, const Mat3 &R, const Vec3 &rho)
{
  const Vec3 rhoCam = rho - R * p.p_BC;
  const Vec3 h = R.col(0);
  const double psi = std::atan2(h.y(), h.x());
  const Mat3 Rz = Eigen::AngleAxisd(psi, Vec3::UnitZ()).toRotationMatrix();
  return p.R_BC.transpose() * (Rz.transpose() * rhoCam).normalized();
}

double virtualVisibility(const OcpProblem &s, const Mat3 &R, const Vec3 &rho, int axis)
{
  const Vec3 n = virtualBearing(s.model, R, rho);
  double da, dnz;
  return axis == 0 ? pairHinge(n.x(), n.z(), s.xMin, s.xMax, s.epsVis, da, dnz)
                   : pairHinge(n.y(), n.z(), s.yMin, s.yMax, s.epsVis, da, dnz);
}

template <class T> void clearJacobian(TermJacobian<T::kRows> &J)
{
  J.dx.setZero();
  J.du.setZero();
}

// ---- evaluation of a term list into the rows of a stage -------------------------------------------------------
// G (may be null: input terms) and H receive the term's Jacobian rows at its offset.
template <int NR> using Gmat = Eigen::Matrix<double, NR, 9>;
template <int NR> using Hmat = Eigen::Matrix<double, NR, 4>;

template <int Rows, int NR> void zeroRows(double *res, int off, Gmat<NR> *G, Hmat<NR> *H)
{
  for (int i = 0; i < Rows; ++i)
    res[off + i] = 0;
  if (G)
    G->template middleRows<Rows>(off).setZero();
  if (H)
    H->template middleRows<Rows>(off).setZero();
}

template <class T, int NR> void evalTerm(const StagePoint &p, double *res, int off, Gmat<NR> *G, Hmat<NR> *H)
{
  if (!H) {
    T::evaluate(p, res + off, nullptr);
    return;
  }
  TermJacobian<T::kRows> J;
  T::evaluate(p, res + off, &J);
  if (G)
    G->template middleRows<T::kRows>(off) = J.dx;
  H->template middleRows<T::kRows>(off) = J.du;
}

// A slot of a term list: one term, or OneOf alternatives sharing their rows.
template <class T> struct Slot
{
  static const char *name(const OcpProblem &s) { return T::active(s) ? T::kName : nullptr; }
  template <int NR> static void eval(const StagePoint &p, double *res, int off, Gmat<NR> *G, Hmat<NR> *H)
  {
    if (T::active(p.s))
      evalTerm<T>(p, res, off, G, H);
    else
      zeroRows<T::kRows>(res, off, G, H);
  }
};
template <class... Alt> struct Slot<OneOf<Alt...>>
{
  static constexpr int kRows = OneOf<Alt...>::kRows;
  static const char *name(const OcpProblem &s)
  {
    const char *n = nullptr;
    ((n == nullptr && Alt::active(s) ? (n = Alt::kName, true) : false), ...);
    return n;
  }
  template <int NR> static void eval(const StagePoint &p, double *res, int off, Gmat<NR> *G, Hmat<NR> *H)
  {
    bool done = false;
    ((!done && Alt::active(p.s) ? (evalAlt<Alt>(p, res, off, G, H), done = true) : false), ...);
    if (!done)
      zeroRows<kRows>(res, off, G, H);
  }
  template <class A, int NR> static void evalAlt(const StagePoint &p, double *res, int off, Gmat<NR> *G, Hmat<NR> *H)
  {
    evalTerm<A>(p, res, off, G, H);
    if constexpr (A::kRows < kRows)
      zeroRows<kRows - A::kRows>(res, off + A::kRows, G, H);
  }
};

template <class... T, size_t... I, int NR>
void evalList(TermList<T...> *, std::index_sequence<I...>, const StagePoint &p, double *res, Gmat<NR> *G, Hmat<NR> *H)
{
  constexpr auto off = TermList<T...>::offsets();
  (Slot<T>::eval(p, res, off[I], G, H), ...);
}
template <class List, int NR> void evalList(const StagePoint &p, double *res, Gmat<NR> *G, Hmat<NR> *H)
{
  evalList(static_cast<List *>(nullptr), std::make_index_sequence<List::kCount>(), p, res, G, H);
}

template <class... T, size_t... I>
void slotsOf(TermList<T...> *, std::index_sequence<I...>, const OcpProblem &s, int row0, TermSlot *out)
{
  constexpr auto off = TermList<T...>::offsets();
  ((out[I] = TermSlot{Slot<T>::name(s), row0 + off[I], T::kRows}), ...);
}
template <class List> void slotsOf(const OcpProblem &s, int row0, TermSlot *out)
{
  slotsOf(static_cast<List *>(nullptr), std::make_index_sequence<List::kCount>(), s, row0, out);
}
} // namespace

// ---- shared stage quantities ------------------------------------------------------------------------------------
StagePoint::StagePoint(const OcpProblem &s_, int k_, const State &x_, const Vec4 &u_, bool jacobian)
    : s(s_), k(k_), x(x_), u(u_)
{
  const ModelParams &p = s.model;
  tf = (k == s.N) ? s.terminal : 1.0;
  RT = x.R.transpose();
  RcT = p.R_BC.transpose();
  bodyRho = RT * x.rho;
  pC = RcT * (bodyRho - p.p_BC);
  const double rRaw = pC.norm();
  const bool degenerate = !(rRaw > 1e-12); // a plan through the target: keep everything finite
  r = degenerate ? 1e-12 : rRaw;
  n = degenerate ? Vec3::UnitZ() : Vec3(pC / r);
  vRel = x.v - s.targetVelocity(k);
  zB = x.R.col(2);
  if (!jacobian)
    return;
  // d pC / d(dtheta, rho), then bearing and range.
  dpC.leftCols<3>() = RcT * skew(bodyRho);
  dpC.rightCols<3>() = RcT * RT;
  const Mat3 dndp = (Mat3::Identity() - n * n.transpose()) / r;
  dn = dndp * dpC;
  dr = n.transpose() * dpC;
}

// ---- the terms ----------------------------------------------------------------------------------------------------
bool PositionTerm::active(const OcpProblem &)
{
  return true;
}
void PositionTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  const Vec3 &pRef = s.pRef[static_cast<size_t>(p.k - 1)];
  for (int i = 0; i < 3; ++i)
    res[i] = p.tf * s.sPos[i] * (p.x.rho[i] - pRef[i]);
  if (!J)
    return;
  clearJacobian<PositionTerm>(*J);
  for (int i = 0; i < 3; ++i)
    J->dx(i, 6 + i) = p.tf * s.sPos[i];
}

bool VelocityTerm::active(const OcpProblem &)
{
  return true;
}
void VelocityTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  for (int i = 0; i < 3; ++i)
    res[i] = p.tf * s.sVel[i] * (p.vRel[i] - s.vRef[i]);
  if (!J)
    return;
  clearJacobian<VelocityTerm>(*J);
  for (int i = 0; i < 3; ++i)
    J->dx(i, i) = p.tf * s.sVel[i];
}

// Tilt, yaw-free: sqrt(2) z_xy / sqrt(1 + z_z), z = R e_z, whose norm is 2 sin(tilt/2) ~ tilt. Monotonic up to upside
// down: the plain z_xy (norm sin(tilt)) would make an inverted vehicle a zero-cost attitude. With a tilt reference
// the same measure is taken in the reference frame (zT = R_ref^T zB).
bool TiltTerm::active(const OcpProblem &)
{
  return true;
}
void TiltTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  const bool tiltRef = !s.tiltRefT.empty();
  const Vec3 zT = tiltRef ? Vec3(s.tiltRefT[static_cast<size_t>(p.k - 1)] * p.zB) : p.zB;
  const double onePlusZ = std::max(1.0 + zT.z(), 1e-6);
  const double tiltScale = s.sTilt * std::sqrt(2.0 / onePlusZ);
  res[0] = tiltScale * zT.x();
  res[1] = tiltScale * zT.y();
  if (!J)
    return;
  clearJacobian<TiltTerm>(*J);
  const Mat3 dzB = -p.x.R * skew(Vec3::UnitZ());
  Eigen::Matrix<double, 2, 3> dTilt = Eigen::Matrix<double, 2, 3>::Zero();
  dTilt(0, 0) = dTilt(1, 1) = tiltScale;
  dTilt(0, 2) = -0.5 * tiltScale * zT.x() / onePlusZ;
  dTilt(1, 2) = -0.5 * tiltScale * zT.y() / onePlusZ;
  if (tiltRef)
    J->dx.block<2, 3>(0, 3) = dTilt * (s.tiltRefT[static_cast<size_t>(p.k - 1)] * dzB);
  else
    J->dx.block<2, 3>(0, 3) = dTilt * dzB;
}

// Perception: n_x / h(n_z) with h a smooth positive max(n_z, delta): equals n_x/n_z in front of the camera and stays
// bounded (|.| <= 1/h) when n_z -> 0 or < 0.
bool PerceptionTerm::active(const OcpProblem &)
{
  return true;
}
void PerceptionTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  const Vec3 &n = p.n;
  const double d2 = 4 * s.percDelta * s.percDelta;
  const double sq = std::sqrt(n.z() * n.z() + d2);
  const double h = 0.5 * (n.z() + sq), dh = 0.5 * (1 + n.z() / sq);
  res[0] = s.sPerc * n.x() / h;
  if (!J)
    return;
  clearJacobian<PerceptionTerm>(*J);
  const RowJ dPerc(1.0 / h, 0.0, -n.x() * dh / (h * h));
  J->dx.block<1, 6>(0, 3) = s.sPerc * dPerc * p.dn;
}

bool VisibilityTerm::active(const OcpProblem &s)
{
  return s.visibility == Visibility::Actual;
}
void VisibilityTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  const Vec3 &n = p.n;
  double dax = 0, dnzx = 0, day = 0, dnzy = 0;
  res[0] = s.sVis * pairHinge(n.x(), n.z(), s.xMin, s.xMax, s.epsVis, dax, dnzx);
  res[1] = s.sVis * pairHinge(n.y(), n.z(), s.yMin, s.yMax, s.epsVis, day, dnzy);
  if (!J)
    return;
  clearJacobian<VisibilityTerm>(*J);
  J->dx.block<1, 6>(0, 3) = s.sVis * (dax * p.dn.row(0) + dnzx * p.dn.row(2));
  J->dx.block<1, 6>(1, 3) = s.sVis * (day * p.dn.row(1) + dnzy * p.dn.row(2));
}

bool VirtualVisibilityTerm::active(const OcpProblem &s)
{
  return s.visibility == Visibility::Virtual;
}
void VirtualVisibilityTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  const State &x = p.x;
  res[0] = s.sVis * virtualVisibility(s, x.R, x.rho, 0);
  res[1] = s.sVis * virtualVisibility(s, x.R, x.rho, 1);
  if (!J)
    return;
  clearJacobian<VirtualVisibilityTerm>(*J);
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
      J->dx(a, 3 + j) = s.sVis * (virtualVisibility(s, Rp, rp, a) - virtualVisibility(s, Rm, rm, a)) / (2 * eps);
  }
}

// Closing speed: g = n^T v_C - r / tcMin, i.e. -rdot - r/tc with rdot = -n^T v_C, v_C = R_BC^T (R^T vRel + w x p_BC).
bool TtcTerm::active(const OcpProblem &s)
{
  return s.constraint == Constraint::Ttc;
}
void TtcTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  const Vec3 w = p.u.tail<3>();
  const Vec3 vC = p.RcT * (p.RT * p.vRel + w.cross(s.model.p_BC));
  double dC = 0;
  res[0] = s.sTtc * centredHinge(p.n.dot(vC) - p.r / s.tcMin, s.epsTtc, dC);
  if (!J)
    return;
  clearJacobian<TtcTerm>(*J);
  const RowJ nT = p.n.transpose();
  const double f = s.sTtc * dC;
  J->dx.block<1, 3>(0, 0) = f * nT * p.RcT * p.RT;
  Eigen::Matrix<double, 1, 6> dg = vC.transpose() * p.dn - p.dr / s.tcMin;
  dg.leftCols<3>() += nT * p.RcT * skew(p.RT * p.vRel);
  J->dx.block<1, 6>(0, 3) += f * dg;
  J->du.block<1, 3>(0, 1) = f * nT * p.RcT * (-skew(s.model.p_BC));
}

bool DistanceTerm::active(const OcpProblem &s)
{
  return s.constraint == Constraint::Distance;
}
void DistanceTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  double dC = 0;
  res[0] = s.sDist * smoothHinge(s.rMin - p.r, s.epsDist, dC);
  if (!J)
    return;
  clearJacobian<DistanceTerm>(*J);
  J->dx.block<1, 6>(0, 3) = -s.sDist * dC * p.dr;
}

// Safety distance: g = rMin + margin - r under the exact-zero C1 hinge of width epsSafety: zero beyond rMin + margin
// (so a weight far above every other term leaves the plan alone there), at full slope epsSafety closer.
bool SafetyDistanceTerm::active(const OcpProblem &s)
{
  return s.sSafety > 0;
}
void SafetyDistanceTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  double dC = 0;
  res[0] = s.sSafety * c1Hinge(s.rMin + s.safetyMargin - p.r, s.epsSafety, dC);
  if (!J)
    return;
  clearJacobian<SafetyDistanceTerm>(*J);
  J->dx.block<1, 6>(0, 3) = -s.sSafety * dC * p.dr;
}

// Tilt limit, soft: c1Hinge(tilt - tiltMax) on the tilt ANGLE, tilt = atan2(|z_xy|, z_z). Its gradient w.r.t. the
// attitude has unit norm at every tilt (the 2 sin(tilt/2) of TiltTerm flattens out towards 180 deg, and any function
// of z_z alone has zero gradient when upside down), so an over-tilted plan is always pushed back towards level.
// Weighted far above the bounded visibility penalty: keeping the target in view never justifies a flip.
bool TiltLimitTerm::active(const OcpProblem &)
{
  return true;
}
void TiltLimitTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  const Vec3 &zB = p.zB;
  const double sXY = std::hypot(zB.x(), zB.y());
  const double tilt = std::atan2(sXY, zB.z());
  double dTiltLim = 0;
  res[0] = s.sTiltLimit * c1Hinge(tilt - s.tiltMax, s.epsTilt, dTiltLim);
  if (!J)
    return;
  clearJacobian<TiltLimitTerm>(*J);
  // d tilt / d zB = (z_z e, -|z_xy|) with e = z_xy/|z_xy|; at exactly level or inverted e is undefined: take e_x so
  // the gradient stays non-zero (any horizontal direction is a descent direction there).
  const Eigen::Vector2d e = sXY > 1e-9 ? Eigen::Vector2d(zB.x() / sXY, zB.y() / sXY) : Eigen::Vector2d(1.0, 0.0);
  const RowJ dTiltdz(zB.z() * e.x(), zB.z() * e.y(), -sXY);
  const RowJ dTiltdth = dTiltdz * (-p.x.R * skew(Vec3::UnitZ()));
  J->dx.block<1, 3>(0, 3) = s.sTiltLimit * dTiltLim * dTiltdth;
}

bool ThrustTerm::active(const OcpProblem &)
{
  return true;
}
void ThrustTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  const double c = s.thrustRef.empty() ? s.cHover : s.thrustRef[static_cast<size_t>(p.k - 1)];
  res[0] = s.sThrust * (p.u[0] - c);
  if (!J)
    return;
  clearJacobian<ThrustTerm>(*J);
  J->du(0, 0) = s.sThrust;
}

bool RatesTerm::active(const OcpProblem &)
{
  return true;
}
void RatesTerm::evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J)
{
  const OcpProblem &s = p.s;
  for (int i = 0; i < 3; ++i)
    res[i] = s.sRate[i] * p.u[1 + i];
  if (!J)
    return;
  clearJacobian<RatesTerm>(*J);
  for (int i = 0; i < 3; ++i)
    J->du(i, 1 + i) = s.sRate[i];
}

// ---- the stage ----------------------------------------------------------------------------------------------------
void evaluateStage(const OcpProblem &s, int k, const State &x, const Vec4 &u, double *res, StageJacobian *J)
{
  const StagePoint p(s, k, x, u, J != nullptr);
  evalList<StageTerms, kStateRows>(p, res, J ? &J->G : nullptr, J ? &J->H : nullptr);
  evalList<InputTerms, kInputRows>(p, res + kStateRows, nullptr, J ? &J->Hu : nullptr);
}

std::array<TermSlot, kTermSlots> termSlots(const OcpProblem &s)
{
  std::array<TermSlot, kTermSlots> out;
  slotsOf<StageTerms>(s, 0, out.data());
  slotsOf<InputTerms>(s, kStateRows, out.data() + StageTerms::kCount);
  return out;
}

void accumulateTermCosts(const double *res, double *cost)
{
  // First row of each slot within the stage, and the end of the stage.
  constexpr std::array<int, kTermSlots + 1> bounds = [] {
    std::array<int, kTermSlots + 1> b{};
    const auto so = StageTerms::offsets();
    const auto io = InputTerms::offsets();
    for (int i = 0; i < StageTerms::kCount; ++i)
      b[static_cast<size_t>(i)] = so[static_cast<size_t>(i)];
    for (int j = 0; j < InputTerms::kCount; ++j)
      b[static_cast<size_t>(StageTerms::kCount + j)] = kStateRows + io[static_cast<size_t>(j)];
    b[kTermSlots] = kStageRows;
    return b;
  }();
  for (size_t i = 0; i < static_cast<size_t>(kTermSlots); ++i) {
    double c = 0;
    for (int r = bounds[i]; r < bounds[i + 1]; ++r)
      c += res[r] * res[r];
    cost[i] += 0.5 * c;
  }
}

} // namespace vpNMPCInternal
