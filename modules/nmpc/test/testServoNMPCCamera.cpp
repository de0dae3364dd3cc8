// vpServoNMPCCamera: the camera-twist model against vpExponentialMap and vpSimulatorCamera, every Jacobian of the
// optimal control problem against central finite differences, term costs, the API's errors and outputs.
#include "vpNMPCCameraOcp.h"

#include "nmpcCameraHinges.h"
#include "nmpcCostEvaluation.h"

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/nmpc/vpServoNMPCCamera.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/sphere/vpFeatureBuilderSphereSO3.h>
#include <visp3/vs/vpServoException.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace vpNMPCCameraInternal;

namespace {
Vec6 randomTwist(std::mt19937 &g, double v, double w)
{
  std::uniform_real_distribution<double> u(-1, 1);
  Vec6 x;
  for (int j = 0; j < 6; ++j)
    x[j] = (j < 3 ? v : w) * u(g);
  return x;
}

vpColVector toVp(const Vec6 &x)
{
  vpColVector v(6);
  for (unsigned int j = 0; j < 6; ++j)
    v[j] = x[static_cast<int>(j)];
  return v;
}

//! The settings of a 4-point problem seen from a random pose near the goal, some points close to the image border
//! and to the distance bound so that every hinge is active somewhere along the horizon.
CameraProblem randomSettings(std::mt19937 &g, int N)
{
  std::uniform_real_distribution<double> u(-1, 1);
  CameraProblem s;
  s.N = N;
  s.dt = 0.04;
  nmpcSetHingeWeights(s);
  s.xiPrev = randomTwist(g, 0.2, 0.3);
  for (int i = 0; i < 4; ++i) {
    PointRef r;
    r.p0 = Vec3(0.3 * u(g), 0.3 * u(g), 0.6 + 0.2 * u(g));
    const vpSphereSO3 q = vpSphereSO3::fromBearing(vpColVector({0.2 * u(g), 0.2 * u(g), 1.0}));
    const vpColVector n = q.bearing();
    const vpMatrix Nq = q.tangentBasis();
    r.nStar = Vec3(n[0], n[1], n[2]);
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 2; ++b)
        r.NStar(a, b) = Nq[a][b];
    r.fallback = r.NStar.col(0);
    r.rStar = 0.8 + 0.2 * u(g);
    s.points.push_back(r);
  }
  prepareInputFactor(s);
  return s;
}
} // namespace

TEST(NMPCCameraModel, ExponentialIsViSPs)
{
  std::mt19937 g(1);
  for (int trial = 0; trial < 200; ++trial) {
    // Angles from 1e-9 to ~1 rad per step: both branches of the closed form.
    const double scale = std::pow(10.0, -9 + 9 * (trial % 10) / 9.0);
    const Vec6 xi = randomTwist(g, 0.5, 25.0) * scale;
    const Pose E = expSE3(xi, 0.04);
    const vpHomogeneousMatrix M = vpExponentialMap::direct(toVp(xi), 0.04);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(E.t[a], M[a][3], 1e-13);
      for (int b = 0; b < 3; ++b)
        EXPECT_NEAR(E.R(a, b), M[a][b], 1e-13);
    }
  }
}

TEST(NMPCCameraModel, StepMatchesSimulatorCamera)
{
  // A point seen through the model after 25 steps of random twists is where vpSimulatorCamera puts it.
  std::mt19937 g(2);
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  robot.setMaxTranslationVelocity(10);
  robot.setMaxRotationVelocity(10);
  const vpHomogeneousMatrix c0Mo(0.1, -0.2, 1.0, 0.1, 0.2, 0.3);
  robot.setPosition(c0Mo.inverse());
  vpPoint P(0.05, 0.1, 0.02);
  P.track(c0Mo);
  const Vec3 p0(P.get_X(), P.get_Y(), P.get_Z());
  Pose T;
  for (int k = 0; k < 25; ++k) {
    const Vec6 xi = randomTwist(g, 0.4, 1.0);
    Pose Tn;
    stepPose(T, xi, 0.04, Tn);
    T = Tn;
    robot.setVelocity(vpRobot::CAMERA_FRAME, toVp(xi));
  }
  P.track(robot.getPosition().inverse());
  const Vec3 p = T.apply(p0);
  EXPECT_NEAR(p.x(), P.get_X(), 1e-12);
  EXPECT_NEAR(p.y(), P.get_Y(), 1e-12);
  EXPECT_NEAR(p.z(), P.get_Z(), 1e-12);
}

TEST(NMPCCameraModel, StepJacobiansMatchFiniteDifferences)
{
  std::mt19937 g(3);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    Pose T;
    T.R = expSE3(randomTwist(g, 1, 10), 0.1).R;
    T.t = Vec3(0.1 * trial, -0.2, 0.5);
    // Rotations per step of 0 to 0.07 rad (the series branch of the closed forms) and up to 0.7 rad (the trigonometric
    // one).
    const Vec6 xi = randomTwist(g, 0.5, trial % 3 == 0 ? 1e-4 : (trial % 3 == 1 ? 1.0 : 10.0));
    Pose Tn;
    Mat6 A, B;
    stepPose(T, xi, 0.04, Tn, &A, &B);
    // d_{k+1} of a perturbed T_k or xi, measured as log(T'_{k+1} T_{k+1}^{-1}) to first order.
    auto delta = [&](const Pose &Tp) {
      const Mat3 W = Tp.R * Tn.R.transpose();
      const Vec3 phi(0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1)));
      const Vec3 rho = Tp.t - W * Tn.t;
      Vec6 d;
      d << rho, phi;
      return d;
    };
    for (int j = 0; j < 6; ++j) {
      Vec6 e = Vec6::Zero();
      e[j] = h;
      // A: T_k -> Exp(+-h e_j) T_k
      Pose Tp, Tm, Tnp, Tnm;
      const Pose Ep = expSE3(e, 1.0), Em = expSE3(-e, 1.0);
      Tp.R = Ep.R * T.R;
      Tp.t = Ep.R * T.t + Ep.t;
      Tm.R = Em.R * T.R;
      Tm.t = Em.R * T.t + Em.t;
      stepPose(Tp, xi, 0.04, Tnp);
      stepPose(Tm, xi, 0.04, Tnm);
      const Vec6 colA = (delta(Tnp) - delta(Tnm)) / (2 * h);
      EXPECT_LT((colA - A.col(j)).norm(), 1e-7) << "A column " << j;
      stepPose(T, xi + e, 0.04, Tnp);
      stepPose(T, xi - e, 0.04, Tnm);
      const Vec6 colB = (delta(Tnp) - delta(Tnm)) / (2 * h);
      EXPECT_LT((colB - B.col(j)).norm(), 1e-8) << "B column " << j;
    }
  }
}

TEST(NMPCCameraOcp, HorizonJacobianMatchesFiniteDifferences)
{
  std::mt19937 g(4);
  int activeImage = 0, activeDist = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int N = 3 + trial % 6;
    const CameraProblem s = randomSettings(g, N);
    CameraHorizonCost cost(&s);
    const int nU = 6 * N, nR = cost.num_residuals();
    std::vector<double> U(static_cast<size_t>(nU));
    for (int k = 0; k < N; ++k) {
      const Vec6 xi = randomTwist(g, 0.8, 1.5);
      for (int j = 0; j < 6; ++j)
        U[static_cast<size_t>(6 * k + j)] = xi[j];
    }
    std::vector<double> r(static_cast<size_t>(nR)), J(static_cast<size_t>(nR * nU)), rp(r), rm(r);
    const double *par[1] = {U.data()};
    double *jac[1] = {J.data()};
    ASSERT_TRUE(cost.Evaluate(par, r.data(), jac));
    {
      Pose T, Tn;
      constexpr auto off = PointTerms::offsets();
      for (int k = 0; k < N; ++k) {
        stepPose(T, Eigen::Map<const Vec6>(U.data() + 6 * k), s.dt, Tn);
        T = Tn;
        for (const PointRef &ref : s.points) {
          double pr[kPointRows];
          evaluatePoint(s, k + 1, ref, T.apply(ref.p0), pr, nullptr);
          activeImage += pr[off[2]] != 0 ? 1 : 0;
          activeDist += pr[off[3]] != 0 ? 1 : 0;
        }
      }
    }
    const double h = 1e-6;
    double worst = 0;
    for (int c = 0; c < nU; ++c) {
      ASSERT_TRUE(nmpcEvaluateAround(cost, U, static_cast<size_t>(c), h, rp, rm));
      for (int row = 0; row < nR; ++row) {
        const double fd = (rp[static_cast<size_t>(row)] - rm[static_cast<size_t>(row)]) / (2 * h);
        const double an = J[static_cast<size_t>(row * nU + c)];
        worst = std::max(worst, std::fabs(fd - an) / (1.0 + std::fabs(fd)));
      }
    }
    EXPECT_LT(worst, 1e-5) << "trial " << trial;
  }
  // The random setups exercise the hinges (not only their zero side).
  EXPECT_GT(activeImage, 10);
  EXPECT_GT(activeDist, 10);
}

TEST(NMPCCameraOcp, SolverRowsHaveTheCostOfTheTerms)
{
  // Half the squared Ceres rows (merged constraint row, factored input rows) differ from the cost of the terms by a
  // constant: same minimiser, same Gauss-Newton model.
  std::mt19937 g(6);
  for (int trial = 0; trial < 5; ++trial) {
    CameraProblem s = randomSettings(g, 4 + 2 * trial);
    s.xiMax = Vec6::Constant(100.0);
    CameraSolverOptions o;
    o.maxIterations = 10;
    o.maxTime = 1.0;
    CameraOcpSolver solver;
    solver.setup(s, o);
    CameraHorizonCost cost(&solver.problem());
    std::vector<double> r(static_cast<size_t>(cost.num_residuals()));
    double offset = 0;
    for (int rep = 0; rep < 4; ++rep) {
      std::vector<double> U(static_cast<size_t>(6 * s.N));
      for (double &u : U)
        u = std::uniform_real_distribution<double>(-1, 1)(g);
      const double *par[1] = {U.data()};
      ASSERT_TRUE(cost.Evaluate(par, r.data(), nullptr));
      double half = 0;
      for (double v : r)
        half += 0.5 * v * v;
      const double c = solver.cost(U);
      if (rep == 0)
        offset = c - half;
      else
        EXPECT_NEAR(c - half, offset, 1e-9 * (1 + c));
    }
  }
}

TEST(NMPCCameraOcp, TangentErrorIsTheClassicalErrorNorm)
{
  // |n [-] n*| is the norm of the tangent part of vpFeatureSphereSO3::error() (the classical task's error).
  std::mt19937 g(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 100; ++trial) {
    vpFeatureSphereSO3 s, sd;
    s.buildFrom(vpColVector({u(g), u(g), u(g) + 0.2}), 1.0);
    sd.buildFrom(vpColVector({u(g), u(g), u(g) + 0.2}), 1.0);
    CameraProblem set;
    PointRef r;
    const vpColVector n = s.getBearing(), nd = sd.getBearing();
    const vpMatrix Nq = sd.getSphereElement().tangentBasis();
    r.p0 = Vec3(n[0], n[1], n[2]);
    r.nStar = Vec3(nd[0], nd[1], nd[2]);
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 2; ++b)
        r.NStar(a, b) = Nq[a][b];
    r.fallback = r.NStar.col(0);
    Eigen::Matrix<double, kPointRows, 1> res;
    set.sTangent = 1;
    evaluatePoint(set, 1, r, r.p0, res.data(), nullptr);
    const vpColVector e = s.error(sd);
    EXPECT_NEAR(std::hypot(res[0], res[1]), std::hypot(e[0], e[1]), 1e-12);
  }
}

// ---------------------------------------------------------------------------------------------------------------
namespace {
struct FourPoints
{
  vpFeatureSphereSO3 s[4], sd[4];
  std::vector<vpPoint> P{vpPoint(-0.1, -0.1, 0), vpPoint(0.1, -0.1, 0), vpPoint(0.1, 0.1, 0), vpPoint(-0.1, 0.1, 0)};
  void build(const vpHomogeneousMatrix &cMo, const vpHomogeneousMatrix &cdMo)
  {
    for (int i = 0; i < 4; ++i) {
      P[static_cast<size_t>(i)].track(cdMo);
      vpFeatureBuilderSphereSO3::create(sd[i], P[static_cast<size_t>(i)]);
      P[static_cast<size_t>(i)].track(cMo);
      vpFeatureBuilderSphereSO3::create(s[i], P[static_cast<size_t>(i)]);
    }
  }
};
} // namespace

namespace {
//! The cost of each term of a plan recomputed from its twists alone, from the definitions of doc/nmpc_camera.md (a
//! weight w contributes w e^2): the points moved by vpExponentialMap (the pose model of vpSimulatorCamera), the
//! tangent error as the angle between the bearings, the range error, the twist and its change (the previous command
//! before stage 0 is zero at the first solve). The two hinges are 0 when every point stays a hinge half-width inside
//! its bound; inside() says whether that premise holds.
struct IndependentTermCosts
{
  double tangent = 0, range = 0, twist = 0, change = 0;
  bool inside = true;
};

IndependentTermCosts independentTermCosts(const vpServoNMPCCameraConfig &c, const vpMatrix &V,
                                          const std::vector<vpPoint> &P, const vpHomogeneousMatrix &cMo,
                                          const vpHomogeneousMatrix &cdMo)
{
  const vpCameraParameters &cam = c.cam;
  IndependentTermCosts t;
  vpHomogeneousMatrix M = cMo;
  vpColVector prev(6, 0.0);
  const unsigned int N = V.getRows();
  for (unsigned int k = 0; k < N; ++k) {
    vpColVector v(6);
    for (unsigned int j = 0; j < 6; ++j)
      v[j] = V[k][j];
    M = vpExponentialMap::direct(v, c.dt).inverse() * M;
    const double tf = k + 1 == N ? c.terminalWeight : 1.0;
    for (const vpPoint &p0 : P) {
      vpPoint p = p0, pd = p0;
      p.track(M);
      pd.track(cdMo);
      const vpColVector a({p.get_X(), p.get_Y(), p.get_Z()}), b({pd.get_X(), pd.get_Y(), pd.get_Z()});
      const double angle =
          std::acos(std::min(1.0, vpColVector::dotProd(a, b) / (a.frobeniusNorm() * b.frobeniusNorm())));
      t.tangent += c.weightTangent * tf * angle * angle;
      t.range += c.weightRange * tf * vpMath::sqr(a.frobeniusNorm() - b.frobeniusNorm());
      const double u = cam.get_u0() + cam.get_px() * p.get_x(), w = cam.get_v0() + cam.get_py() * p.get_y();
      const double margin = 2 * c.imageBoundSmoothing * cam.get_px(); // pixels
      t.inside = t.inside && p.get_Z() > 0 && u > c.boundUMin + margin && u < c.boundUMax - margin &&
                 w > c.boundVMin + margin && w < c.boundVMax - margin &&
                 a.frobeniusNorm() > c.distanceMin + 2 * c.distanceSmoothing;
    }
    for (unsigned int j = 0; j < 6; ++j) {
      const double we = j < 3 ? c.weightTranslation : c.weightRotation;
      const double wc = j < 3 ? c.weightTranslationChange : c.weightRotationChange;
      t.twist += we * v[j] * v[j];
      t.change += wc * vpMath::sqr(v[j] - prev[j]);
    }
    prev = v;
  }
  return t;
}
} // namespace

TEST(ServoNMPCCamera, TermCostsAreTheDocumentedCostsOfThePlanAndBoundsHold)
{
  FourPoints f;
  const vpHomogeneousMatrix cMo(0.1, 0.05, 0.8, 0.1, -0.1, 2.0), cdMo(0, 0, 1, 0, 0, 0);
  f.build(cMo, cdMo);
  vpServoNMPCCamera task;
  task.setVelocityLimits(vpColVector({0.1, 0.2, 0.3, 0.4, 0.5, 0.6}));
  for (int i = 0; i < 4; ++i)
    task.addFeature(f.s[i], f.sd[i]);
  const vpColVector v = task.computeControlLaw();
  const vpServoNMPCSummary &sum = task.getLastSolveSummary();
  EXPECT_TRUE(sum.status == vpServoNMPCSummary::STATUS_CONVERGED ||
              sum.status == vpServoNMPCSummary::STATUS_ITERATION_LIMIT);
  ASSERT_EQ(sum.nbTerms, 6u);
  const vpMatrix V = task.getPredictedTwists();
  ASSERT_EQ(V.getRows(), 10u);
  // Each reported term is its definition evaluated on the returned plan (relative 1e-9: the rollouts agree to
  // 1e-12, NMPCCameraModel.StepMatchesSimulatorCamera), and the final cost is their sum.
  const IndependentTermCosts t = independentTermCosts(task.getConfig(), V, f.P, cMo, cdMo);
  ASSERT_TRUE(t.inside) << "the plan must keep every point clear of both hinges for their costs to be 0";
  EXPECT_NEAR(sum.termCost("feature_tangent"), t.tangent, 1e-9 * t.tangent);
  EXPECT_NEAR(sum.termCost("feature_range"), t.range, 1e-9 * (1 + t.range));
  EXPECT_NEAR(sum.termCost("twist"), t.twist, 1e-9 * t.twist);
  EXPECT_NEAR(sum.termCost("twist_change"), t.change, 1e-9 * t.change);
  EXPECT_EQ(sum.termCost("image_bound"), 0.0);
  EXPECT_EQ(sum.termCost("distance"), 0.0);
  const double total = t.tangent + t.range + t.twist + t.change;
  EXPECT_NEAR(sum.finalCost, total, 1e-9 * total);
  const double lim[6] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  for (unsigned int k = 0; k < V.getRows(); ++k)
    for (unsigned int j = 0; j < 6; ++j)
      EXPECT_LE(std::fabs(V[k][j]), lim[j] + 1e-12);
  for (unsigned int j = 0; j < 6; ++j)
    EXPECT_EQ(v[j], V[0][j]);
  // A rotation of 2 rad about the optical axis: the first twist turns the camera the right way (w_z > 0 turns the
  // points by -w_z, towards the goal).
  EXPECT_GT(v[5], 0.1);
  // The predicted image points start at the measurement.
  const vpMatrix X = task.getPredictedImagePoints();
  ASSERT_EQ(X.getRows(), 11u);
  ASSERT_EQ(X.getCols(), 8u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(X[0][2 * i], f.P[static_cast<size_t>(i)].get_x(), 1e-12);
    EXPECT_NEAR(X[0][2 * i + 1], f.P[static_cast<size_t>(i)].get_y(), 1e-12);
  }
}

TEST(ServoNMPCCamera, AtTheGoalTheTwistIsZero)
{
  FourPoints f;
  const vpHomogeneousMatrix cdMo(0, 0, 1, 0, 0, 0);
  f.build(cdMo, cdMo);
  vpServoNMPCCamera task;
  for (int i = 0; i < 4; ++i)
    task.addFeature(f.s[i], f.sd[i]);
  const vpColVector v = task.computeControlLaw();
  EXPECT_LT(v.frobeniusNorm(), 1e-9);
  EXPECT_LT(task.getError().frobeniusNorm(), 1e-12);
}

TEST(ServoNMPCCamera, BadInputThrowsAndLeavesTheTaskUnchanged)
{
  vpServoNMPCCamera task;
  EXPECT_THROW(task.computeControlLaw(), vpServoException); // no feature
  EXPECT_THROW(task.getError(), vpServoException);
  EXPECT_THROW(task.setHorizon(0, 0.04), vpServoException);
  EXPECT_THROW(task.setHorizon(10, -1), vpServoException);
  EXPECT_THROW(task.setImageBound(300, 200, 10, 470), vpServoException);
  EXPECT_THROW(task.setImageBound(330, 630, 10, 470), vpServoException); // principal point outside
  EXPECT_THROW(task.setVelocityLimits(0, 1), vpServoException);
  EXPECT_THROW(task.setVelocityLimits(vpColVector(5, 1.0)), vpServoException);
  EXPECT_THROW(task.setVelocityLimits(std::nan(""), 1), vpServoException);
  EXPECT_THROW(task.setCameraParameters(vpCameraParameters(-1, 600, 320, 240)), vpServoException);
  vpServoNMPCCameraConfig bad;
  bad.weightImageBound = -1;
  EXPECT_THROW(task.setConfig(bad), vpServoException);
  EXPECT_THROW(vpServoNMPCCamera{bad}, vpServoException);
  const vpServoNMPCCameraConfig def;
  const double twistMax[6] = {0.5, 0.5, 0.5, 1.0, 1.0, 1.0}; // documented: 0.5 m/s and 1 rad/s per axis
  ASSERT_EQ(vpServoNMPCCameraConfig::defaultTwistMax().size(), 6u);
  for (unsigned int j = 0; j < 6; ++j)
    EXPECT_EQ(vpServoNMPCCameraConfig::defaultTwistMax()[j], twistMax[j]);
  EXPECT_EQ(task.getConfig().horizon, def.horizon);
  EXPECT_EQ(task.getConfig().dt, def.dt);
  EXPECT_EQ(task.getConfig().boundUMin, def.boundUMin);
  EXPECT_EQ(task.getConfig().twistMax[0], def.twistMax[0]);
  EXPECT_EQ(task.getConfig().weightImageBound, def.weightImageBound);

  FourPoints f;
  f.build(vpHomogeneousMatrix(0.05, 0, 1.1, 0, 0, 0.5), vpHomogeneousMatrix(0, 0, 1, 0, 0, 0));
  for (int i = 0; i < 4; ++i)
    task.addFeature(f.s[i], f.sd[i]);
  const vpColVector v1 = task.computeControlLaw();
  const vpMatrix plan = task.getPredictedTwists();
  const vpServoNMPCSummary sum = task.getLastSolveSummary();
  // An invalid range on one feature: throws, the plan and the summary stay.
  f.s[2].buildFrom(f.s[2].getBearing(), 1e-9);
  EXPECT_THROW(task.computeControlLaw(), vpServoException);
  f.sd[1].buildFrom(f.sd[1].getBearing(), 1e9);
  EXPECT_THROW(task.computeControlLaw(), vpServoException);
  const vpMatrix plan2 = task.getPredictedTwists();
  for (unsigned int k = 0; k < plan.getRows(); ++k)
    for (unsigned int j = 0; j < 6; ++j)
      EXPECT_EQ(plan[k][j], plan2[k][j]);
  EXPECT_EQ(task.getLastSolveSummary().finalCost, sum.finalCost);
  for (unsigned int j = 0; j < 6; ++j)
    EXPECT_TRUE(std::isfinite(v1[j]));
}

TEST(ServoNMPCCamera, DegenerateInputGivesAFiniteTwist)
{
  // Points behind the camera and at the camera centre (range 1e-6): valid input, finite bounded output.
  vpFeatureSphereSO3 s[3], sd[3];
  s[0].buildFrom(vpColVector({0, 0, -1}), 1.0);
  s[1].buildFrom(vpColVector({1, 0, 0}), 1e-6);
  s[2].buildFrom(vpColVector({0, 1, 0.001}), 1e6);
  for (int i = 0; i < 3; ++i)
    sd[i].buildFrom(vpColVector({0.1 * i, 0, 1}), 1.0);
  vpServoNMPCCamera task;
  for (int i = 0; i < 3; ++i)
    task.addFeature(s[i], sd[i]);
  for (int it = 0; it < 3; ++it) {
    const vpColVector v = task.computeControlLaw();
    for (unsigned int j = 0; j < 6; ++j) {
      EXPECT_TRUE(std::isfinite(v[j]));
      EXPECT_LE(std::fabs(v[j]), task.getConfig().twistMax[j]);
    }
  }
}

TEST(ServoNMPCCamera, FeatureChangesReshapeTheProblem)
{
  FourPoints f;
  f.build(vpHomogeneousMatrix(0.05, 0, 1.1, 0, 0, 0.5), vpHomogeneousMatrix(0, 0, 1, 0, 0, 0));
  vpServoNMPCCamera task;
  task.setHorizon(5, 0.05);
  task.addFeature(f.s[0], f.sd[0]);
  task.computeControlLaw();
  EXPECT_EQ(task.getPredictedImagePoints().getCols(), 2u);
  for (int i = 1; i < 4; ++i)
    task.addFeature(f.s[i], f.sd[i]);
  EXPECT_EQ(task.getNumberOfFeatures(), 4u);
  task.computeControlLaw();
  EXPECT_EQ(task.getPredictedImagePoints().getCols(), 8u);
  EXPECT_EQ(task.getPredictedTwists().getRows(), 5u);
  EXPECT_EQ(task.getError().size(), 12u);
  task.clearFeatures();
  EXPECT_EQ(task.getNumberOfFeatures(), 0u);
  EXPECT_THROW(task.computeControlLaw(), vpServoException);
}
