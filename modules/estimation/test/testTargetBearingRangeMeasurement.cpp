// The measurement model of vpTargetMotionEstimator (vpTargetBearingRangeMeasurement.h): the converted position
// against ViSP's frame transforms, its covariance against a Monte-Carlo of the camera's pixel and range noise, the
// covariance derivative and the bearing-correlation correction against finite differences, and the per-model update
// against the information form of the Kalman update and the Gaussian log-density.
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRzyxVector.h>

#include "vpTargetBearingRangeMeasurement.h"

using namespace vpTargetEstimation;

namespace {
using Config = vpTargetMotionEstimatorConfig;

Mat3 eig(const vpRotationMatrix &R)
{
  Mat3 M;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      M(i, j) = R[i][j];
  return M;
}

//! Unit bearing of the normalised image point (x, y).
Vec3 bearing(double x, double y)
{
  return Vec3(x, y, 1.0).normalized();
}

//! The measurement model of \p cfg.
BearingRangeMeasurement model(const Config &cfg)
{
  BearingRangeMeasurement m;
  m.configure(cfg);
  return m;
}
} // namespace

TEST(TargetBearingRangeMeasurement, PositionIsTheTargetThroughTheCameraFrames)
{
  Config cfg;
  const BearingRangeMeasurement m = model(cfg);
  const vpRotationMatrix R_WB(vpRzyxVector(0.4, -0.1, 0.2));
  const Mat3 RWB = eig(R_WB);
  const Vec3 n = bearing(0.2, -0.15);
  const double r = 7.5;
  // World point of c_p = r n through wMc = wMb bMc (the body at the origin: the body-to-target vector).
  const vpHomogeneousMatrix wMc = vpHomogeneousMatrix(vpTranslationVector(0, 0, 0), R_WB) *
                                  vpHomogeneousMatrix(vpTranslationVector(cfg.p_BC), cfg.R_BC);
  const vpColVector pW = wMc * vpColVector({r * n[0], r * n[1], r * n[2], 1.0});
  const Vec3 z = m.position(RWB, n, r);
  EXPECT_LT((z - Vec3(pW[0], pW[1], pW[2])).norm(), 1e-12);
  EXPECT_NEAR(m.range(RWB, z), r, 1e-12);
  EXPECT_LT((m.cameraToWorld(RWB) - eig(vpRotationMatrix(wMc.getRotationMatrix()))).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(TargetBearingRangeMeasurement, CovarianceIsTheSensorNoise)
{
  // The sensor (as vpCameraSensorModel): pixel noise on u and v, the range multiplied by 1 + sigma_r N; the sample
  // covariance of r n against the model, small noises so that the first-order model holds (to ~1e-3).
  Config cfg;
  cfg.pixelNoise = 0.5;
  cfg.rangeNoise = 0.01;
  const BearingRangeMeasurement m = model(cfg);
  const double px = cfg.cam.get_px(), py = cfg.cam.get_py();
  std::mt19937_64 rng(9);
  std::normal_distribution<double> N(0.0, 1.0);
  for (const Vec3 &n : {bearing(0.0, 0.0), bearing(0.4, -0.3)}) {
    const double r = 12.0;
    const int S = 200000;
    Vec3 mean = Vec3::Zero();
    Mat3 C = Mat3::Zero();
    for (int s = 0; s < S; ++s) {
      const double x = n[0] / n[2] + cfg.pixelNoise * N(rng) / px, y = n[1] / n[2] + cfg.pixelNoise * N(rng) / py;
      const Vec3 z = bearing(x, y) * r * (1.0 + cfg.rangeNoise * N(rng)) - r * n;
      mean += z / S;
      C += z * z.transpose() / S;
    }
    C -= mean * mean.transpose();
    const Mat3 R = m.cameraCovariance(n, r);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(R(i, j), C(i, j), 6.0 * std::sqrt((R(i, i) * R(j, j) + R(i, j) * R(i, j)) / S) + 1e-3 * R.norm())
            << i << j;
    // World axes: R_WC Rc R_WC^T, with the floor of (1e-6 m)^2.
    const Mat3 RWC = eig(vpRotationMatrix(vpRzyxVector(0.3, 0.2, -0.1)));
    const Mat3 Rw = m.worldCovariance(RWC, n, r);
    EXPECT_LT((RWC.transpose() * Rw * RWC - R - 1e-12 * Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12 * R.norm());
  }
}

TEST(TargetBearingRangeMeasurement, CovarianceDerivativeMatchesFiniteDifferences)
{
  Config cfg;
  cfg.pixelNoise = 1.7;
  cfg.rangeNoise = 0.088;
  const BearingRangeMeasurement m = model(cfg);
  const double x = 0.3, y = -0.2, rho = 15.0, h = 1e-6;
  for (int dm = 0; dm < 2; ++dm) {
    const double dx = dm == 0 ? h : 0.0, dy = dm == 1 ? h : 0.0;
    const Mat3 fd =
        (m.cameraCovariance(bearing(x + dx, y + dy), rho) - m.cameraCovariance(bearing(x - dx, y - dy), rho)) /
        (2.0 * h);
    const Mat3 d = m.cameraCovariance(bearing(x, y), rho, dm);
    EXPECT_LT((d - fd).cwiseAbs().maxCoeff(), 1e-6 * d.cwiseAbs().maxCoeff()) << dm;
  }
}

TEST(TargetBearingRangeMeasurement, CorrelationCorrectionIsTheFirstOrderBiasOfTheGain)
{
  // E[K(dm) (z - p)] = sum_j dK/dm_j E[dm_j (z - p)], E[dm_j (z - p)] = rho sigma_j^2 J_j (J_j the tangential move of
  // the converted point per unit of image coordinate j): dK/dm_j by central differences of K = P H^T (P_pp + R)^-1,
  // J_j by central differences of the converted point. The correction is minus that.
  Config cfg;
  cfg.pixelNoise = 1.7;
  cfg.rangeNoise = 0.088;
  const BearingRangeMeasurement m = model(cfg);
  const Mat3 RWB = eig(vpRotationMatrix(vpRzyxVector(0.2, 0.05, -0.1))), RWC = m.cameraToWorld(RWB);
  const double x = 0.25, y = 0.1, rho = 10.0, h = 1e-6;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Matrix<double, 12, 12> A;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      A(i, j) = N(rng);
  const Mat12 P = A * A.transpose() + Mat12::Identity();
  auto gain = [&](const Vec3 &n) -> Mat123 {
    const Mat3 S = P.block<3, 3>(0, 0) + m.worldCovariance(RWC, n, rho);
    return P.block<12, 3>(0, 0) * S.inverse();
  };
  const Vec3 n = bearing(x, y);
  const Mat123 K = gain(n);
  const Mat3 S = P.block<3, 3>(0, 0) + m.worldCovariance(RWC, n, rho);
  const Eigen::LLT<Mat3> llt(S);
  const double sig2[2] = {std::pow(cfg.pixelNoise / cfg.cam.get_px(), 2),
                          std::pow(cfg.pixelNoise / cfg.cam.get_py(), 2)};
  Vec12 expected = Vec12::Zero();
  for (int j = 0; j < 2; ++j) {
    const double dx = j == 0 ? h : 0.0, dy = j == 1 ? h : 0.0;
    const Vec3 np = bearing(x + dx, y + dy), nm = bearing(x - dx, y - dy);
    const Mat123 dK = (gain(np) - gain(nm)) / (2.0 * h);
    const Vec3 J = RWC * (np - nm) / (2.0 * h); // d(R_WC n) / dm_j per unit range
    expected -= dK * (rho * sig2[j] * J);
  }
  const Vec12 c = m.bearingCorrelationCorrection(RWC, n, rho, K, llt);
  EXPECT_LT((c - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.cwiseAbs().maxCoeff());
  EXPECT_GT(expected.cwiseAbs().maxCoeff(), 1e-6); // not a trivial zero
}

TEST(TargetBearingRangeMeasurement, UpdateIsTheKalmanUpdateOfEachModel)
{
  // Information form: P+ = (P^-1 + H^T R^-1 H)^-1, x+ = x + P+ H^T R^-1 y + correction; the log-likelihood is the
  // Gaussian log-density of y ~ N(0, S) up to the constant -3/2 log(2 pi).
  Config cfg;
  const BearingRangeMeasurement m = model(cfg);
  const Mat3 RWB = eig(vpRotationMatrix(vpRzyxVector(-0.3, 0.1, 0.0))), RWC = m.cameraToWorld(RWB);
  const Vec3 n = bearing(-0.1, 0.05);
  const double r = 8.0;
  const Vec3 z = m.position(RWB, n, r);
  const Mat3 Rw = m.worldCovariance(RWC, n, r);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> N(0.0, 1.0);
  StepRecord e;
  for (int j = 0; j < 2; ++j) {
    Eigen::Matrix<double, 12, 12> A;
    for (int i = 0; i < 12; ++i) {
      e.xm[j][i] = N(rng);
      for (int k = 0; k < 12; ++k)
        A(i, k) = 0.5 * N(rng);
    }
    e.xm[j].head<3>() += z;
    e.Pm[j] = A * A.transpose() + 0.1 * Mat12::Identity();
  }
  const StepRecord before = e;
  double logLik[kMaxModels] = {};
  BearingRangeMeasurement::ModelInnovations in;
  ASSERT_TRUE(BearingRangeMeasurement::modelInnovations(2, z, Rw, e, in));
  m.updateModels(in, z, Rw, RWC, n, r, e, logLik);
  Eigen::Matrix<double, 3, 12> H = Eigen::Matrix<double, 3, 12>::Zero();
  H.leftCols<3>().setIdentity();
  for (int j = 0; j < 2; ++j) {
    const Mat12 Pplus = (before.Pm[j].inverse() + H.transpose() * Rw.inverse() * H).inverse();
    const Vec3 y = z - before.xm[j].head<3>();
    const Mat3 S = before.Pm[j].block<3, 3>(0, 0) + Rw;
    const Mat123 K = Pplus * H.transpose() * Rw.inverse();
    const Vec12 xplus = before.xm[j] + K * y + m.bearingCorrelationCorrection(RWC, n, r, K, Eigen::LLT<Mat3>(S));
    EXPECT_LT((e.Pm[j] - Pplus).cwiseAbs().maxCoeff(), 1e-9 * Pplus.cwiseAbs().maxCoeff()) << j;
    EXPECT_LT((e.xm[j] - xplus).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + xplus.cwiseAbs().maxCoeff())) << j;
    const double logDensity =
        -0.5 * y.dot(S.inverse() * y) - 0.5 * std::log(S.determinant()) - 1.5 * std::log(2 * M_PI);
    EXPECT_NEAR(logLik[j], logDensity + 1.5 * std::log(2 * M_PI), 1e-9 * (1.0 + std::fabs(logDensity))) << j;
  }
  // An innovation covariance that is not positive definite: false, nothing written.
  StepRecord bad = before;
  bad.Pm[1] = -10.0 * Mat12::Identity();
  const StepRecord badBefore = bad;
  BearingRangeMeasurement::ModelInnovations badIn;
  EXPECT_FALSE(BearingRangeMeasurement::modelInnovations(2, z, Rw, bad, badIn));
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(bad.xm[j], badBefore.xm[j]);
    EXPECT_EQ(bad.Pm[j], badBefore.Pm[j]);
  }
}
