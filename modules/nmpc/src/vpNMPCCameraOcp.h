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
 * d_{k+1} = Ad(E_k^{-1}) d_k + B_k dxi_k, B_k the left Jacobian of xi -> E(xi)^{-1} (evaluated with 6-dimensional
 * Ceres jets on the closed-form exponential), and d p_{i,k} / d d_k = [I, -[p_{i,k}]x].
 *
 * Terms of stage k = 1..N: for each point i the PointTerms (tangent error 2, range error 1, image bound 1, distance 1),
 * then the InputTerms of xi_{k-1} (twist effort 6, twist change 6); each row is sqrt(w) psi(e) (the activations of
 * vpNMPCActivations.h, the row layout of vpNMPCTerms.h's TermList), and the cost is half their sum of squares.
 *
 * Rows given to Ceres (fewer, same minimiser: the solve time is dominated by forming J^T J, linear in the rows): per
 * point the tangent and range rows and one constraint row sqrt(image^2 + distance^2); per stage 6 input rows, the
 * rows of L^T U_j - d_j for each axis j, with L L^T = H_j the (tridiagonal) Hessian of the axis' effort + change
 * cost over the horizon and L d_j = its linear term (from the twist applied before stage 0): half their squares is
 * the input cost up to a constant.
 */
#ifndef VP_NMPC_CAMERA_OCP_INTERNAL_H
#define VP_NMPC_CAMERA_OCP_INTERNAL_H

#include "vpNMPCActivations.h"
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

//! Everything the cost needs; weights are square-rooted (a row is sqrt(w) psi(e)).
struct CameraSettings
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
  //! Cholesky factor of the input cost per axis (prepareInputFactor()): L(k, k) = inDiag[6k + j], L(k + 1, k) =
  //! inOff[6k + j].
  std::vector<double> inDiag, inOff;
  int M() const { return static_cast<int>(points.size()); }
};

//! The quantities of point i at stage k that several terms share.
struct PointAt
{
  const CameraSettings &s;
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
  static void evaluate(const CameraSettings &s, const Vec6 &xi, const Vec6 &xiPrev, double *res);
};
//! xi_{k-1} - xi_{k-2} (xiPrev at k = 1), quadratic, weights sChange (per axis).
struct TwistChangeTerm
{
  static constexpr const char *kName = "twist_change";
  static constexpr int kRows = 6;
  static void evaluate(const CameraSettings &s, const Vec6 &xi, const Vec6 &xiPrev, double *res);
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
void prepareInputFactor(CameraSettings &s);

//! The point rows of point i at stage k (1..N) seen at p; Jacobian w.r.t. p into J when not null.
void evaluatePoint(const CameraSettings &s, int k, const PointRef &ref, const Vec3 &p, double *res,
                   Eigen::Matrix<double, kPointRows, 3> *J);

//! The whole horizon as one cost block: parameters U = [xi_0 .. xi_{N-1}] (6N), residuals N stageRows(M).
class CameraHorizonCost final : public ceres::CostFunction
{
public:
  explicit CameraHorizonCost(const CameraSettings *s);
  bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
  const CameraSettings *m_s;
  mutable Eigen::Matrix<double, 6, Eigen::Dynamic> m_S, m_Stmp;       // d d_k / d U, columns of xi_0..xi_{k-1}
  mutable Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> m_Gp; // point rows of a stage w.r.t. d_k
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
  void setup(const CameraSettings &s, const Vec6 &xiMax, int maxIterations, double maxTime);
  CameraSettings &settings() { return m_s; }
  const CameraSettings &settings() const { return m_s; }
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
  CameraSettings m_s;
  std::vector<double> m_U;
  mutable std::vector<double> m_res;
  std::unique_ptr<CameraHorizonCost> m_cost;
  std::unique_ptr<ceres::Problem> m_problem;
  ceres::Solver::Options m_options;
  int m_builtN = -1, m_builtM = -1;
};

} // namespace vpNMPCCameraInternal
#endif
