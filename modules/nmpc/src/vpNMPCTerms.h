/*
 * Internal (not installed): the terms of vpServoNMPC's optimal control problem. Each objective and soft constraint
 * is a small term, a residual e (with its Jacobian), an activation psi and a (square-rooted) weight w, whose rows are
 * w psi(e); Ceres minimises half their sum of squares. The terms of a stage are listed once, in row order, in
 * StageTerms (functions of the state x_k and the input u_{k-1}) and InputTerms (functions of u_{k-1} only); their
 * row offsets and the stage's row counts are derived from that list at compile time.
 */
#ifndef VP_NMPC_TERMS_INTERNAL_H
#define VP_NMPC_TERMS_INTERNAL_H

#include "vpNMPCActivations.h"
#include "vpNMPCModel.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace vpNMPCInternal {
struct OcpProblem;

// ---------------------------------------------------------------------------------------------------------------
//! The quantities of stage k that several terms share, computed once per stage evaluation (the camera-frame target
//! point, bearing, range, relative velocity, body z axis and, for a Jacobian, the bearing and range derivatives
//! w.r.t. the error state (dtheta, drho)).
struct StagePoint
{
  StagePoint(const OcpProblem &s, int k, const State &x, const Vec4 &u, bool jacobian);
  const OcpProblem &s;
  const int k;      //!< stage, 1..N
  const State &x;   //!< x_k
  const Vec4 &u;    //!< u_{k-1} = [c, w], applied over the step ending at x_k
  double tf;        //!< terminal factor: s.terminal at k = N, else 1
  Mat3 RT, RcT;     //!< R_WB^T, R_BC^T
  Vec3 bodyRho, pC; //!< R^T rho, camera-frame target point
  double r;         //!< range |pC| (1e-12 for a plan through the target, which keeps everything finite)
  Vec3 n;           //!< bearing pC / r
  Vec3 vRel;        //!< v - v_T,k
  Vec3 zB;          //!< body z axis R e_z
  Eigen::Matrix<double, 3, 6> dpC, dn; //!< d pC, d n / d(dtheta, drho) (jacobian only)
  Eigen::Matrix<double, 1, 6> dr;      //!< d r / d(dtheta, drho) (jacobian only)
};

//! Jacobian of a term of R rows: w.r.t. the error state of x_k [dv, dtheta, drho] and w.r.t. u_{k-1}.
template <int R> struct TermJacobian
{
  Eigen::Matrix<double, R, 9> dx;
  Eigen::Matrix<double, R, 4> du;
};

/*
 * A term: kName (the name vpServoNMPCSummary reports), kRows, active(s) (whether the settings use it; fixed for a
 * problem setup) and evaluate(p, res, J), which writes its kRows rows into res and, when J is not null, every entry
 * of their Jacobian. Its comment states residual, activation and weight.
 */
//! rho_k - p*_k, quadratic, weight sPos (times the terminal factor at k = N).
struct PositionTerm
{
  static constexpr const char *kName = "position";
  static constexpr int kRows = 3;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! (v_k - v_T,k) - v*, quadratic, weight sVel (times the terminal factor at k = N).
struct VelocityTerm
{
  static constexpr const char *kName = "velocity";
  static constexpr int kRows = 3;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! sqrt(2) zT_xy / sqrt(1 + zT_z), zT = R_ref^T R e_z (norm 2 sin(tilt/2), yaw free), quadratic, weight sTilt.
struct TiltTerm
{
  static constexpr const char *kName = "tilt";
  static constexpr int kRows = 2;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! n_x / h(n_z), h a smooth positive max(n_z, delta), quadratic, weight sPerc.
struct PerceptionTerm
{
  static constexpr const char *kName = "perception";
  static constexpr int kRows = 1;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! (x_min n_z <= n_x <= x_max n_z, the same in y), pairHinge() with epsVis, weight sVis (visibility = Actual).
struct VisibilityTerm
{
  static constexpr const char *kName = "visibility";
  static constexpr int kRows = 2;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! VisibilityTerm on the bearing in the yaw-only virtual camera (visibility = Virtual; Jacobian by central
//! differences, an ablation variant).
struct VirtualVisibilityTerm
{
  static constexpr const char *kName = "virtual_visibility";
  static constexpr int kRows = 2;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! Closing speed n^T v_C - r / tcMin (-rdot <= r / tcMin), centredHinge() with epsTtc, weight sTtc (constraint = Ttc).
struct TtcTerm
{
  static constexpr const char *kName = "ttc";
  static constexpr int kRows = 1;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! rMin - r, smoothHinge() with epsDist, weight sDist (constraint = Distance).
struct DistanceTerm
{
  static constexpr const char *kName = "distance";
  static constexpr int kRows = 1;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! rMin + safetyMargin - r, c1Hinge() with epsSafety, weight sSafety (active when sSafety > 0), beside the range
//! constraint: the floor under it that the plan gives up the image bound for.
struct SafetyDistanceTerm
{
  static constexpr const char *kName = "safety_distance";
  static constexpr int kRows = 1;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! tilt - tiltMax on the tilt angle atan2(|z_xy|, z_z), c1Hinge() with epsTilt, weight sTiltLimit.
struct TiltLimitTerm
{
  static constexpr const char *kName = "tilt_limit";
  static constexpr int kRows = 1;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! c_{k-1} - c_ref,k (cHover or thrustRef), quadratic, weight sThrust.
struct ThrustTerm
{
  static constexpr const char *kName = "thrust";
  static constexpr int kRows = 1;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};
//! w_{k-1} (body rates), quadratic, weight sRate.
struct RatesTerm
{
  static constexpr const char *kName = "rates";
  static constexpr int kRows = 3;
  static bool active(const OcpProblem &s);
  static void evaluate(const StagePoint &p, double *res, TermJacobian<kRows> *J);
};

//! Alternatives sharing the same rows: at most one is active for a given setup (the first active one is evaluated);
//! with none active the rows are zero. Keeps the residual layout, and with it the solver's arithmetic, the same for
//! every choice of constraint or visibility variant.
template <class... Alt> struct OneOf
{
  static constexpr int kRows = std::max({Alt::kRows...});
};

//! The terms of one stage, in row order. Adding a term: write it (above and in vpNMPCTerms.cpp) and list it here.
template <class... Terms> struct TermList
{
  static constexpr int kCount = sizeof...(Terms);
  static constexpr int kRows = (0 + ... + Terms::kRows);
  //! Row of each term within the list.
  static constexpr std::array<int, kCount> offsets()
  {
    std::array<int, kCount> o{};
    const int rows[] = {Terms::kRows...};
    for (int i = 1; i < kCount; ++i)
      o[static_cast<size_t>(i)] = o[static_cast<size_t>(i - 1)] + rows[i - 1];
    return o;
  }
};

using StageTerms =
    TermList<PositionTerm, VelocityTerm, TiltTerm, PerceptionTerm, OneOf<VisibilityTerm, VirtualVisibilityTerm>,
             OneOf<TtcTerm, DistanceTerm>, SafetyDistanceTerm, TiltLimitTerm>;
using InputTerms = TermList<ThrustTerm, RatesTerm>;

//! Rows of one stage: the state terms at x_k, then the input terms of the control applied over the preceding step.
constexpr int kStateRows = StageTerms::kRows;
constexpr int kInputRows = InputTerms::kRows;
constexpr int kStageRows = kStateRows + kInputRows;
//! Term slots of a stage (an OneOf counts once), state terms first.
constexpr int kTermSlots = StageTerms::kCount + InputTerms::kCount;

//! Jacobian of the rows of one stage: state rows w.r.t. the error state of x_k (G) and u_{k-1} (H), input rows
//! w.r.t. u_{k-1} (Hu).
struct StageJacobian
{
  Eigen::Matrix<double, kStateRows, 9> G;
  Eigen::Matrix<double, kStateRows, 4> H;
  Eigen::Matrix<double, kInputRows, 4> Hu;
};

//! The kStageRows rows of stage k (1..N) at state x = x_k with u = u_{k-1}, into res; their Jacobian into J when
//! not null. Allocation free.
void evaluateStage(const OcpProblem &s, int k, const State &x, const Vec4 &u, double *res, StageJacobian *J);

//! One term slot of a stage: the name of its active term (nullptr if no term of the slot is active for these
//! settings), its first row within the stage and its row count.
struct TermSlot
{
  const char *name = nullptr;
  int row = 0;
  int rows = 0;
};
//! The slots of a stage in row order, for settings s.
std::array<TermSlot, kTermSlots> termSlots(const OcpProblem &s);
//! Adds each slot's cost 1/2 |rows|^2 of the stage rows \e res (as given by evaluateStage()) to cost[slot].
void accumulateTermCosts(const double *res, double *cost);

} // namespace vpNMPCInternal
#endif
