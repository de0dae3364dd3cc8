#include "vpTargetBearingRangeMeasurement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vpTargetEstimation {
void BearingRangeMeasurement::configure(const vpTargetMotionEstimatorConfig &cfg)
{
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m_RBC(i, j) = cfg.R_BC[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)];
  m_pBC = Vec3(cfg.p_BC[0], cfg.p_BC[1], cfg.p_BC[2]);
  m_sigmaX = cfg.pixelNoise / cfg.cam.get_px();
  m_sigmaY = cfg.pixelNoise / cfg.cam.get_py();
  m_rangeNoise = cfg.rangeNoise;
}

Mat3 BearingRangeMeasurement::cameraCovariance(const Vec3 &n, double rho, int dm) const
{
  const Mat3 nnT = n * n.transpose();
  const Mat3 Pt = Mat3::Identity() - nnT;
  Mat3 D = Mat3::Zero();
  D(0, 0) = m_sigmaX * m_sigmaX;
  D(1, 1) = m_sigmaY * m_sigmaY;
  const double sr2 = m_rangeNoise * m_rangeNoise * rho * rho;
  if (dm < 0)
    return (rho * n[2]) * (rho * n[2]) * (Pt * D * Pt) + sr2 * nnT;
  const Vec3 dn = n[2] * Pt.col(dm);
  const Mat3 dnnT = dn * n.transpose() + n * dn.transpose();
  return rho * rho * (2.0 * n[2] * dn[2] * (Pt * D * Pt) - n[2] * n[2] * (dnnT * D * Pt + Pt * D * dnnT)) + sr2 * dnnT;
}

Mat3 BearingRangeMeasurement::worldCovariance(const Mat3 &RWC, const Vec3 &n, double rho) const
{
  Mat3 Rw = RWC * cameraCovariance(n, rho) * RWC.transpose();
  Rw = 0.5 * (Rw + Rw.transpose());
  Rw.diagonal().array() += 1e-12;
  return Rw;
}

Vec12 BearingRangeMeasurement::bearingCorrelationCorrection(const Mat3 &RWC, const Vec3 &n, double rho, const Mat123 &K,
                                                            const Eigen::LLT<Mat3> &llt) const
{
  const Mat3 Pt = Mat3::Identity() - n * n.transpose();
  const double sig2[2] = {m_sigmaX * m_sigmaX, m_sigmaY * m_sigmaY};
  Vec3 v = Vec3::Zero();
  for (int j = 0; j < 2; ++j) {
    const Mat3 dR = RWC * cameraCovariance(n, rho, j) * RWC.transpose();
    const Vec3 Jj = RWC * (n[2] * Pt.col(j));
    v += rho * sig2[j] * (dR * llt.solve(Jj));
  }
  return K * v;
}

bool BearingRangeMeasurement::factorInnovation(const Mat12 &P, const Mat3 &Rw, Eigen::LLT<Mat3> &llt)
{
  Mat3 S = P.block<3, 3>(0, 0) + Rw;
  S = 0.5 * (S + S.transpose());
  llt.compute(S);
  return llt.info() == Eigen::Success;
}

bool BearingRangeMeasurement::modelInnovations(int n, const Vec3 &z, const Mat3 &Rw, const StepRecord &e,
                                               ModelInnovations &out)
{
  for (int j = 0; j < n; ++j) {
    if (!factorInnovation(e.Pm[j], Rw, out.llt[j]))
      return false;
    const Vec3 yj = z - e.xm[j].head<3>();
    out.nis[j] = yj.dot(out.llt[j].solve(yj));
  }
  out.n = n;
  return true;
}

double BearingRangeMeasurement::ModelInnovations::smallestNIS() const
{
  double smallest = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j)
    smallest = std::min(smallest, nis[j]);
  return smallest;
}

void BearingRangeMeasurement::updateModels(const ModelInnovations &in, const Vec3 &z, const Mat3 &Rw, const Mat3 &RWC,
                                           const Vec3 &bearing, double rho, StepRecord &e, double *logLik) const
{
  for (int j = 0; j < in.n; ++j) {
    const Mat3 L = in.llt[j].matrixL();
    logLik[j] = -0.5 * in.nis[j] - (std::log(L(0, 0)) + std::log(L(1, 1)) + std::log(L(2, 2)));
  }
  for (int j = 0; j < in.n; ++j) {
    const Vec3 yj = z - e.xm[j].head<3>();
    const Mat123 PHt = e.Pm[j].block<12, 3>(0, 0);
    const Mat123 K = in.llt[j].solve(PHt.transpose()).transpose();
    e.xm[j] += K * yj + bearingCorrelationCorrection(RWC, bearing, rho, K, in.llt[j]);
    Mat12 IKH = Mat12::Identity();
    IKH.block<12, 3>(0, 0) -= K;
    e.Pm[j] = IKH * e.Pm[j] * IKH.transpose() + K * Rw * K.transpose();
    e.Pm[j] = 0.5 * (e.Pm[j] + e.Pm[j].transpose());
  }
}
} // namespace vpTargetEstimation
