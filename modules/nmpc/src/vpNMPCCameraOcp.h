/*
 * Internal (not installed): the optimal control problem of vpServoNMPCCamera, a velocity-controlled 6-DOF camera
 * (the vpSimulatorCamera model) observing M points as spherical features with their ranges.
 *
 * Model. The input of step k is the camera twist xi_k = (v_k, w_k) (camera frame, held over dt). The camera moves by
 * E_k = Exp(xi_k dt) in SE(3) (frame k+1 seen from frame k, exactly what vpSimulatorCamera applies), so a static point
 * seen at p in camera frame k is seen at p' = E_k^{-1} p in frame k+1. The state is the pose T_k of the camera frame
 * of stage 0 in the camera frame of stage k: p_{i,k} = T_k p_{i,0}, T_0 = I, T_{k+1} = E_k^{-1} T_k. The measured
 * features give p_{i,0} = r_i n_i.
 *
 * Sensitivities. Perturbing T_k on the left, T_k = Exp(d_k) T_k (d = (rho, phi), Exp(d) p ~ p + rho + phi x p):
 * d_{k+1} = Ad(E_k^{-1}) d_k + B_k dxi_k, B_k = -dt J_l(-dt xi_k) with J_l the left Jacobian of SE(3) (closed form),
 * and d p_{i,k} / d d_k = [I, -[p_{i,k}]x].
 *
 * Terms of stage k = 1..N: for each point i the PointTerms (tangent error 2, range error 1, image bound 1, distance 1),
 * then the InputTerms of xi_{k-1} (twist effort 6, twist change 6); each row is sqrt(w) psi(e) (the activations of
 * vpNMPCActivations.h, the row layout of vpNMPCTerms.h's TermList), and the cost is half their sum of squares.
 *
 * Solver rows (fewer, same minimiser): per point the tangent and range rows and one constraint row
 * sqrt(image^2 + distance^2); per stage 6 input rows, the rows of L^T U_j - d_j for each axis j, with L L^T = H_j the
 * (tridiagonal) Hessian of the axis' effort + change cost over the horizon and L d_j = its linear term (from the twist
 * applied before stage 0): half their squares is the input cost up to a constant.
 *
 * Solve (CameraLM): the iteration of Ceres' TRUST_REGION minimizer with LEVENBERG_MARQUARDT, Jacobi scaling and the
 * twist bounds as box constraints (projection of every trial point, projected Armijo line search), the iteration of
 * vpNMPCHorizonLM.h, with a stage-wise linear algebra instead of the dense 6N-column Jacobian. The point rows of stage
 * k depend on the pose perturbation d_k only (G_k, 4M x 6); the input rows couple neighbouring twists only. The damped
 * Gauss-Newton step is the linear-quadratic problem
 *
 *   min_du sum_k [ g_k^T dd_k + 1/2 dd_k^T W_k dd_k ] + g_in^T du + 1/2 du^T (H_in + Lambda) du,
 *   dd_{k+1} = A_k dd_k + B_k du_k, dd_0 = 0,
 *
 * with W_k = G_k^T G_k, g_k = G_k^T r_k, H_in = J_in^T J_in (block tridiagonal, diagonal blocks), solved by a backward
 * Riccati recursion over the state (dd_k, du_{k-1}) (12, the previous twist carries the twist-change coupling) and a
 * forward pass: the step of the normal equations in exact arithmetic, O(N) per iteration. The gradient is the adjoint
 * recursion, the column norms of J (Jacobi scaling, LM diagonal) the Lyapunov recursion, as in vpNMPCHorizonLM.h.
 * CameraHorizonCost (the same rows as one dense Ceres cost block) is kept as the reference the tests compare with.
 */
#ifndef VP_NMPC_CAMERA_OCP_INTERNAL_H
#define VP_NMPC_CAMERA_OCP_INTERNAL_H

#include "vpNMPCActivations.h"
#include "vpNMPCLevenbergMarquardt.h"
#include "vpNMPCTerms.h" // TermList

#include <Eigen/Core>
#include <ceres/ceres.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace vpNMPCCameraInternal {
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

//! A rigid transformation p -> R p + t.
struct Pose
{
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  Vec3 apply(const Vec3 &p) const { return R * p + t; }
};

//! E(xi dt) = Exp(xi dt), xi = (v, w), the SE(3) exponential (ViSP's vpExponentialMap::direct()).
Pose expSE3(const Vec6 &xi, double dt);
//! One model step: T_{k+1} = E(xi dt)^{-1} T_k; with A, B not null, the left-perturbation Jacobians
//! d_{k+1} = A d_k + B dxi.
void stepPose(const Pose &T, const Vec6 &xi, double dt, Pose &Tn, Mat6 *A = nullptr, Mat6 *B = nullptr);

//! One point of the problem: its measured position at stage 0 and its desired bearing (with the tangent basis of
//! the desired feature) and range.
struct PointRef
{
  Vec3 p0;                           //!< r n of the measured feature, camera frame of stage 0
  Vec3 nStar;                        //!< desired bearing
  Eigen::Matrix<double, 3, 2> NStar; //!< tangent basis N(q*) of the desired feature
  Vec3 fallback;                     //!< N(q*) e_1, the axis of boxminus for an antipodal bearing
  double rStar = 1;                  //!< desired range
};

//! Everything the cost needs (what is minimised; CameraSolverOptions say how); weights are square-rooted (a row is
//! sqrt(w) psi(e)).
struct CameraProblem
{
  int N = 10;
  double dt = 0.04;
  double sTangent = 1, sRange = 1, terminal = 1, sImage = 1, sDist = 1;
  Vec6 sEffort = Vec6::Ones(), sChange = Vec6::Ones();
  double xMin = -0.5, xMax = 0.5, yMin = -0.4, yMax = 0.4; //!< image bound, normalised coordinates
  double epsImage = 0.01;                                  //!< half-width of the image-bound hinge (normalised)
  double rMin = 0.1, epsDist = 0.02;                       //!< distance bound and its hinge half-width (m)
  std::vector<PointRef> points;
  Vec6 xiPrev = Vec6::Zero(); //!< twist applied before stage 0 (for the twist-change rows of stage 1)
  Vec6 xiMax = Vec6::Ones();  //!< the box |xi_kj| <= xiMax[j] of every twist
  //! Cholesky factor of the input cost per axis (prepareInputFactor()): L(k, k) = inDiag[6k + j], L(k + 1, k) =
  //! inOff[6k + j].
  std::vector<double> inDiag, inOff;
  int M() const { return static_cast<int>(points.size()); }
};

//! The quantities of point i at stage k that several terms share.
struct PointAt
{
  const CameraProblem &s;
  const PointRef &ref;
  Vec3 p;    //!< camera-frame position at stage k
  double r;  //!< |p| (1e-12 at the centre, which keeps everything finite)
  Vec3 n;    //!< bearing p / r
  Mat3 dn;   //!< d n / d p
  double tf; //!< terminal factor at k = N, else 1
};

//! Jacobian of a point term of R rows w.r.t. the point p (3) at its stage.
template <int R> using PointJacobian = Eigen::Matrix<double, R, 3>;

/*
 * Point terms: kName (as vpServoNMPCSummary reports it), kRows, evaluate(p, res, J). Input terms: evaluate(s, xi,
 * xiPrev, res, Jxi, JxiPrev).
 */
//! n [-] n* = N*^T theta(n* -> n), the tangent error on the sphere (its norm is the angle between the bearings, the
//! norm of the classical vpFeatureSphereSO3 error), quadratic, weight sTangent (x terminal at k = N).
struct TangentTerm
{
  static constexpr const char *kName = "feature_tangent";
  static constexpr int kRows = 2;
  static void evaluate(const PointAt &p, double *res, PointJacobian<kRows> *J);
};
//! r - r*, quadratic, weight sRange (x terminal at k = N).
struct RangeTerm
{
  static constexpr const char *kName = "feature_range";
  static constexpr int kRows = 1;
  static void evaluate(const PointAt &p, double *res, PointJacobian<kRows> *J);
};
//! x_min n_z <= n_x <= x_max n_z (and y), centredHinge() of each side with half-width epsImage (zero from epsImage
//! inside the bound on), summed per axis; one row, the norm of the x and y violations; weight sImage.
struct ImageBoundTerm
{
  static constexpr const char *kName = "image_bound";
  static constexpr int kRows = 1;
  static void evaluate(const PointAt &p, double *res, PointJacobian<kRows> *J);
};
//! r_min - r, centredHinge() with half-width epsDist, weight sDist.
struct DistanceBoundTerm
{
  static constexpr const char *kName = "distance";
  static constexpr int kRows = 1;
  static void evaluate(const PointAt &p, double *res, PointJacobian<kRows> *J);
};
//! xi_{k-1}, quadratic, weights sEffort (per axis).
struct TwistEffortTerm
{
  static constexpr const char *kName = "twist";
  static constexpr int kRows = 6;
  static void evaluate(const CameraProblem &s, const Vec6 &xi, const Vec6 &xiPrev, double *res);
};
//! xi_{k-1} - xi_{k-2} (xiPrev at k = 1), quadratic, weights sChange (per axis).
struct TwistChangeTerm
{
  static constexpr const char *kName = "twist_change";
  static constexpr int kRows = 6;
  static void evaluate(const CameraProblem &s, const Vec6 &xi, const Vec6 &xiPrev, double *res);
};

using PointTerms = vpNMPCInternal::TermList<TangentTerm, RangeTerm, ImageBoundTerm, DistanceBoundTerm>;
using InputTerms = vpNMPCInternal::TermList<TwistEffortTerm, TwistChangeTerm>;
constexpr int kPointRows = PointTerms::kRows;
constexpr int kInputRows = InputTerms::kRows;
constexpr int kTermSlots = PointTerms::kCount + InputTerms::kCount;
//! Names of the term slots in row order (point terms, summed over the points, then input terms).
std::array<const char *, kTermSlots> termNames();
//! Rows given to Ceres per point (tangent 2, range 1, constraint 1) and per stage (input 6).
constexpr int kSolverPointRows = 4;
constexpr int kSolverInputRows = 6;
//! Ceres rows of one stage for M points.
inline int stageRows(int M)
{
  return kSolverPointRows * M + kSolverInputRows;
}
//! Fill s.inDiag, s.inOff from s.N, s.sEffort, s.sChange.
void prepareInputFactor(CameraProblem &s);

//! The point rows of point i at stage k (1..N) seen at p; Jacobian w.r.t. p into J when not null.
void evaluatePoint(const CameraProblem &s, int k, const PointRef &ref, const Vec3 &p, double *res,
                   Eigen::Matrix<double, kPointRows, 3> *J);

//! The solver rows of point i at stage k (1..N) seen at p: tangent (2), range, constraint (the norm of the image-bound
//! and distance rows); their Jacobian w.r.t. the left perturbation d_k of the pose T_k into G when not null.
void pointSolverRows(const CameraProblem &s, int k, const PointRef &ref, const Vec3 &p, double *res,
                     Eigen::Matrix<double, kSolverPointRows, 6> *G);
//! The 6 input rows of stage k + 1 (k = 0..N-1) at U: L^T U - d per axis, d by forward substitution (d holds d_{k-1} on
//! entry, d_k on return).
void inputSolverRows(const CameraProblem &s, int k, const double *U, Vec6 &d, double *res);

//! Where the roll-out writes the Jacobians of step k (each when not null).
struct PoseStepJacobian
{
  Mat6 *A = nullptr, *B = nullptr;
};
/*!
  The roll-out of U (6N values) over the pose model from T_0 = I, the one loop behind every evaluation of the horizon:
  for k = 0..N-1 the step T_k -> T_{k+1} with xi_k (its Jacobians into jac(k)), then visit(k, T_{k+1}).
*/
template <class Jac, class Visit> void rolloutPoses(const CameraProblem &s, const double *U, Jac jac, Visit visit)
{
  Pose T, Tn;
  for (int k = 0; k < s.N; ++k) {
    const PoseStepJacobian J = jac(k);
    stepPose(T, Eigen::Map<const Vec6>(U + 6 * k), s.dt, Tn, J.A, J.B);
    T = Tn;
    visit(k, T);
  }
}

//! The whole horizon as one cost block: parameters U = [xi_0 .. xi_{N-1}] (6N), residuals N stageRows(M).
class CameraHorizonCost final : public ceres::CostFunction
{
public:
  explicit CameraHorizonCost(const CameraProblem *s);
  bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
  const CameraProblem *m_s;
  mutable Eigen::Matrix<double, 6, Eigen::Dynamic> m_S, m_Stmp; // d d_k / d U, columns of xi_0..xi_{k-1}
};

//! Levenberg-Marquardt on the solver rows of the horizon with the stage-wise linear algebra (file comment).
class CameraLM : public vpNMPCLevenbergMarquardt::StagewiseLMWorkspace
{
public:
  //! Size the workspace for horizon N (the only place that allocates).
  void resize(int N);
  /*!
    Minimise 1/2 |r(U)|^2 (the solver rows of s) over U (6N values, in: warm start, out: the lowest-cost iterate)
    within |U_kj| <= s.xiMax[j]. Allocation free when resize(s.N) was called before.
  */
  vpNMPCLevenbergMarquardt::StagewiseLMSummary solve(const CameraProblem &s, double *U,
                                                     const vpNMPCLevenbergMarquardt::StagewiseLMOptions &o);

  //! Linearise at U (residual cost, stage Jacobians, gradient, squared column norms of J). False if not finite.
  bool linearize(const CameraProblem &s, const double *U);
  //! After linearize(): the damped step (J^T J + diag(damping)) du = -J^T r and the model decrease
  //! -(J du)^T (r + J du / 2). False if a stage's 6x6 block is not positive definite.
  bool dampedStep(const double *damping, double *du, double &modelDecrease);

  //! Cost 1/2 |r|^2 of the solver rows at U, +inf if not finite.
  double cost(const CameraProblem &s, const double *U) const;
  //! Directional derivative of the cost at U along d (forward sensitivities, O(N)); NaN if not finite.
  double directionalDerivative(const CameraProblem &s, const double *U, const double *d) const;

private:
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  using Vec12 = Eigen::Matrix<double, 12, 1>;
  using Mat6x12 = Eigen::Matrix<double, 6, 12>;

  // Linearisation, per step k = 0..N-1 (d_k -> d_{k+1} with xi_k; stage k + 1 at T_{k+1}).
  std::vector<Mat6> m_A, m_B, m_W;     // A_k, B_k; G^T G of stage k + 1
  std::vector<Vec6> m_gx;              // G^T r of stage k + 1
  std::vector<Mat6x12> m_K;            // feedback gain of the Riccati step on (dd_k, du_{k-1})
  std::vector<Vec6> m_kff;             // its feed-forward
  std::vector<double> m_resIn;         // 6N input rows
  std::vector<double> m_lDiag, m_lOff; // their Jacobian: row q = 6k + j is lDiag[q] at twist k, lOff[q] at k + 1
  std::vector<double> m_hDiag, m_hOff; // H_in: diagonal, coupling of twists k and k + 1 (per axis)
  std::vector<double> m_gIn;           // J_in^T r_in
};

//! How CameraOcpSolver minimises a CameraProblem.
struct CameraSolverOptions
{
  int maxIterations = 10;
  double maxTime = 0.04; //!< s
  //! Solve with CameraLM (stage-wise, default) or with ceres::Solve() on CameraHorizonCost (the reference).
  bool structuredSolve = true;
};

struct CameraSolveReport
{
  bool usable = false;
  int iterations = 0;
  double initialCost = 0, finalCost = 0;
  double totalTime = 0, preprocessorTime = 0, jacobianTime = 0, residualTime = 0, linearSolverTime = 0;
  std::string termination, message;
  bool converged = false; //!< Ceres CONVERGENCE
};

class CameraOcpSolver
{
public:
  //! (Re)build when N or M change (the plan restarts from zero twists); otherwise refresh bounds and options.
  void setup(const CameraProblem &s, const CameraSolverOptions &o);
  CameraProblem &problem() { return m_s; }
  const CameraProblem &problem() const { return m_s; }
  //! Solve from the current plan (warm start done by the caller).
  CameraSolveReport solve();
  std::vector<double> &controls() { return m_U; }
  const std::vector<double> &controls() const { return m_U; }
  //! Drop the applied first twist, repeat the last one.
  void shiftPlan();
  //! Every twist of the plan to zero.
  void resetPlan();
  //! Cost 1/2 |r|^2 of U; per term slot into cost (kTermSlots, termNames() order) when not null. Allocation free
  //! after the first call.
  double cost(const std::vector<double> &U, double *termCost = nullptr) const;
  //! Poses T_0..T_N of the rollout of U.
  void rollout(const std::vector<double> &U, std::vector<Pose> &T) const;

private:
  CameraProblem m_s;
  std::vector<double> m_U;
  mutable std::vector<double> m_res;
  std::unique_ptr<CameraHorizonCost> m_cost;
  std::unique_ptr<ceres::Problem> m_problem;
  ceres::Solver::Options m_options;
  CameraLM m_lm;
  vpNMPCLevenbergMarquardt::StagewiseLMOptions m_lmOptions;
  bool m_structuredSolve = true;
  int m_builtN = -1, m_builtM = -1;
};

} // namespace vpNMPCCameraInternal
#endif
