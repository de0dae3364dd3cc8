#include "targetMotionTestSupport.h"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRzyxVector.h>
#include <visp3/quadrotor/vpCameraSensorModel.h>

vpTargetMotionEstimatorConfig singerImmConfig()
{
  vpTargetMotionEstimatorConfig c;
  c.motionModel = vpTargetMotionEstimatorConfig::MOTION_SINGER_ACCELERATION;
  c.sigmaAcceleration = 6.0;
  c.sigmaAccelerationQuiet = 0.3;
  c.manoeuvreFrequencies = {0.7, 1.4};
  c.adaptiveFrequency = false;
  c.restModel = false;
  return c;
}

vpColVector col(const Vec3 &v)
{
  vpColVector c(3);
  for (unsigned int i = 0; i < 3; ++i)
    c[i] = v[i];
  return c;
}
Vec3 eig(const vpColVector &c)
{
  return Vec3(c[0], c[1], c[2]);
}
Mat3 eig(const vpRotationMatrix &R)
{
  return eigOf<3, 3>(R);
}
Mat9 eig9(const vpMatrix &P)
{
  return eigOf<9, 9>(P);
}
Vec9 stateOf(const vpTargetMotionEstimator &e)
{
  Vec9 x;
  x << eig(e.getRelativePosition()), eig(e.getTargetVelocity()), eig(e.getTargetAcceleration());
  return x;
}

Attitude attitude(double yaw, double pitch, double roll)
{
  Attitude a;
  a.R = vpRotationMatrix(vpRzyxVector(yaw, pitch, roll));
  a.q = vpQuaternionVector(a.R);
  return a;
}

double normalQuantile(double p)
{
  // Bisection on the normal CDF 0.5 erfc(-z / sqrt 2): exact to double precision after 200 halvings.
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double chiSquareQuantile(double p, double dof)
{
  const double z = normalQuantile(p), c = 2.0 / (9.0 * dof);
  const double s = 1.0 - c + z * std::sqrt(c);
  return dof * s * s * s;
}

Measurement measure(const vpTargetMotionEstimatorConfig &cfg, const Vec3 &pRel_W, const vpRotationMatrix &R_WB,
                    double sigmaPx, double sigmaR, std::mt19937_64 &rng)
{
  std::normal_distribution<double> N(0.0, 1.0);
  const Mat3 RWB = eig(R_WB), RBC = eig(cfg.R_BC);
  const Vec3 pC = RBC.transpose() * (RWB.transpose() * pRel_W - eig(cfg.p_BC));
  Measurement m;
  const double nu = N(rng), nv = N(rng), nr = N(rng);
  if (pC[2] <= 1e-6)
    return m;
  const double u = cfg.cam.get_u0() + cfg.cam.get_px() * pC[0] / pC[2] + sigmaPx * nu;
  const double v = cfg.cam.get_v0() + cfg.cam.get_py() * pC[1] / pC[2] + sigmaPx * nv;
  const double x = (u - cfg.cam.get_u0()) / cfg.cam.get_px(), y = (v - cfg.cam.get_v0()) / cfg.cam.get_py();
  const double nrm = std::sqrt(x * x + y * y + 1.0);
  m.n = col(Vec3(x / nrm, y / nrm, 1.0 / nrm));
  m.r = pC.norm() * std::max(1e-3, 1.0 + sigmaR * nr);
  m.valid = true;
  return m;
}

Measurement exact(const vpTargetMotionEstimatorConfig &cfg, const Vec3 &pRel, const vpRotationMatrix &R)
{
  std::mt19937_64 rng(0);
  return measure(cfg, pRel, R, 0.0, 0.0, rng);
}

SingerTruth::SingerTruth(double tau, double sigma, double T)
{
  const double a = 1.0 / tau;
  auto g = [a](double s) {
    return Vec3((a * s - 1.0 + std::exp(-a * s)) / (a * a), (1.0 - std::exp(-a * s)) / a, std::exp(-a * s));
  };
  F << 1.0, T, g(T)[0], 0.0, 1.0, g(T)[1], 0.0, 0.0, g(T)[2];
  const int n = 2000; // even
  Q.setZero();
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const Vec3 gi = g(T * i / n);
    Q += w * gi * gi.transpose();
  }
  Q *= 2.0 * sigma * sigma * a * T / (3.0 * n);
  L = Q.llt().matrixL();
}

void SingerTruth::step(Vec9 &x, std::mt19937_64 &rng) const
{
  std::normal_distribution<double> N(0.0, 1.0);
  for (int ax = 0; ax < 3; ++ax) {
    const Vec3 s(x[ax], x[3 + ax], x[6 + ax]);
    const Vec3 s1 = F * s + L * Vec3(N(rng), N(rng), N(rng));
    x[ax] = s1[0];
    x[3 + ax] = s1[1];
    x[6 + ax] = s1[2];
  }
}

Mat3 convertedCovariance(const vpTargetMotionEstimatorConfig &cfg, const Vec3 &n, double r)
{
  const Mat3 Pt = Mat3::Identity() - n * n.transpose();
  Mat3 D = Mat3::Zero();
  D(0, 0) = std::pow(cfg.pixelNoise / cfg.cam.get_px(), 2);
  D(1, 1) = std::pow(cfg.pixelNoise / cfg.cam.get_py(), 2);
  return r * r * n[2] * n[2] * Pt * D * Pt + std::pow(cfg.rangeNoise * r, 2) * n * n.transpose();
}

namespace {
/*!
  Reference: the textbook converted-measurement Kalman filter, R evaluated at the measured bearing and range, no
  gate, no correction; written here from the test's own Singer discretisation. It runs on the same data to show what
  the estimator's choices buy.
*/
struct ReferenceFilter
{
  Mat9 F, Q;
  Vec9 x = Vec9::Zero();
  Mat9 P = Mat9::Zero();
  Vec3 vPrev = Vec3::Zero();
  bool init = false;
  ReferenceFilter(const SingerTruth &truth, const vpTargetMotionEstimatorConfig &cfg)
  {
    F.setZero();
    Q.setZero();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        F.block<3, 3>(3 * i, 3 * j) = truth.F(i, j) * Mat3::Identity();
        Q.block<3, 3>(3 * i, 3 * j) = truth.Q(i, j) * Mat3::Identity();
      }
    Q.block<3, 3>(0, 0) += std::pow(cfg.velocityNoise * cfg.dt, 2) * Mat3::Identity();
  }
  void step(const vpTargetMotionEstimatorConfig &cfg, const Vec3 &v, const Measurement &m, const vpRotationMatrix &RWB)
  {
    const Mat3 RWC = eig(RWB) * eig(cfg.R_BC);
    const Vec3 n = eig(m.n);
    const Vec3 z = eig(RWB) * (eig(cfg.R_BC) * n * m.r + eig(cfg.p_BC));
    const Mat3 R = RWC * convertedCovariance(cfg, n, m.r) * RWC.transpose();
    if (!init) {
      x.setZero();
      x.head<3>() = z;
      P.setZero();
      P.block<3, 3>(0, 0) = R;
      P.block<3, 3>(3, 3) = std::pow(cfg.initialVelocityStd, 2) * Mat3::Identity();
      P.block<3, 3>(6, 6) = std::pow(cfg.initialAccelerationStd, 2) * Mat3::Identity();
      init = true;
    } else {
      x = F * x;
      x.head<3>() -= 0.5 * cfg.dt * (vPrev + v);
      P = F * P * F.transpose() + Q;
      const Mat3 S = P.block<3, 3>(0, 0) + R;
      const Eigen::Matrix<double, 9, 3> K = P.block<9, 3>(0, 0) * S.inverse();
      x += K * (z - x.head<3>());
      P = P - K * P.block<3, 9>(0, 0);
      P = 0.5 * (P + P.transpose());
    }
    vPrev = v;
  }
};
} // namespace

ConsistencyResult runConsistency(const vpTargetMotionEstimatorConfig &cfg, int M, int K, double sigmaPx, double sigmaR,
                                 unsigned int seed, bool switchingTruth, JerkTruth *jerkTruth)
{
  ConsistencyResult res;
  res.nees.assign(K, 0.0);
  res.nis.assign(K, 0.0);
  res.neesReference.assign(K, 0.0);
  const SingerTruth truth(cfg.tau, cfg.sigmaAcceleration, cfg.dt);
  // Switching truth (the IMM's assumption): the Singer model of sigmaAccelerationQuiet (mode 0) or sigmaAcceleration
  // (mode 1), the mode a Markov chain switching with probability 1 - exp(-modeSwitchRate dt) per step, drawn 0.5 / 0.5
  // at the start; its own generator so that the single-model runs draw the same numbers as without it.
  const SingerTruth quietTruth(cfg.tau, cfg.sigmaAccelerationQuiet, cfg.dt);
  const double pSwitch = 1.0 - std::exp(-cfg.modeSwitchRate * cfg.dt);
  std::mt19937_64 modeRng(seed + 1000u);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double Trun = K * cfg.dt;
  auto rDes = [Trun](double t) { return 11.0 - 9.0 * std::cos(2.0 * M_PI * t / Trun); };
  auto rDesDot = [Trun](double t) { return 9.0 * 2.0 * M_PI / Trun * std::sin(2.0 * M_PI * t / Trun); };
  auto psiDes = [](double t) { return 0.3 * std::sin(0.5 * t); };
  auto psiDesDot = [](double t) { return 0.15 * std::cos(0.5 * t); };
  auto dDes = [&](double t) { return Vec3(rDes(t) * std::cos(psiDes(t)), rDes(t) * std::sin(psiDes(t)), 0.0); };
  auto dDesDot = [&](double t) {
    const double r = rDes(t), rd = rDesDot(t), p = psiDes(t), pd = psiDesDot(t);
    return Vec3(rd * std::cos(p) - r * pd * std::sin(p), rd * std::sin(p) + r * pd * std::cos(p), 0.0);
  };

  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int m = 0; m < M; ++m) {
    vpTargetMotionEstimator est(cfg);
    ReferenceFilter ref(truth, cfg);
    Vec9 xT = Vec9::Zero(); // target [p_T, v_T, a_T] (world)
    for (int i = 0; i < 3; ++i) {
      xT[3 + i] = cfg.initialVelocityStd * N(rng);
      xT[6 + i] = cfg.initialAccelerationStd * N(rng);
    }
    if (jerkTruth)
      for (int i = 0; i < 3; ++i)
        jerkTruth->j[i] = cfg.initialJerkStd * N(rng);
    Vec3 pV = xT.head<3>() - dDes(0.0), v = xT.segment<3>(3) - dDesDot(0.0);
    const double ph1 = 6.0 * N(rng), ph2 = 6.0 * N(rng);
    int mode = (switchingTruth && U(modeRng) < 0.5) ? 0 : 1;
    for (int k = 0; k < K; ++k) {
      const double t = k * cfg.dt;
      if (k > 0) {
        const Vec3 pRelPrev = xT.head<3>() - pV;
        if (switchingTruth && U(modeRng) < pSwitch)
          mode = 1 - mode;
        if (jerkTruth)
          jerkTruth->step(xT, rng);
        else
          (mode == 0 ? quietTruth : truth).step(xT, rng);
        const Vec3 vNew = xT.segment<3>(3) - dDesDot(t) + 1.0 * (pRelPrev - dDes(t - cfg.dt));
        pV += 0.5 * cfg.dt * (v + vNew) + cfg.velocityNoise * cfg.dt * Vec3(N(rng), N(rng), N(rng));
        v = vNew;
      }
      const Vec3 pRel = xT.head<3>() - pV;
      const Attitude att =
          attitude(std::atan2(pRel[1], pRel[0]), 0.15 * std::sin(1.3 * t + ph1), 0.15 * std::sin(0.9 * t + ph2));
      est.propagate(col(v), att.q);
      const Measurement z = measure(cfg, pRel, att.R, sigmaPx, sigmaR, rng);
      EXPECT_TRUE(z.valid);
      const Status st = est.update(z.n, z.r);
      res.rejected += (st == vpTargetMotionEstimator::UPDATE_REJECTED_OUTLIER);
      res.reinitialised += (st == vpTargetMotionEstimator::UPDATE_REINITIALISED);
      ref.step(cfg, v, z, att.R);
      res.modeFraction += (mode == 1 ? 1.0 : 0.0) / (M * K);
      res.manoeuvreProbability[mode] += est.getManoeuvreProbability();
      ++res.modeSteps[mode];
      Vec9 x;
      x << pRel, xT.segment<3>(3), xT.segment<3>(6);
      const Vec9 e = x - stateOf(est), eRef = x - ref.x;
      res.nees[k] += e.dot(eig9(est.getCovariance()).ldlt().solve(e)) / M;
      res.neesReference[k] += eRef.dot(ref.P.ldlt().solve(eRef)) / M;
      if (k > 0)
        res.nis[k] += est.getLastNIS() / M;
    }
  }
  res.neesLo = chiSquareQuantile(0.025, 9.0 * M) / M;
  res.neesHi = chiSquareQuantile(0.975, 9.0 * M) / M;
  res.nisLo = chiSquareQuantile(0.025, 3.0 * M) / M;
  res.nisHi = chiSquareQuantile(0.975, 3.0 * M) / M;
  int inNees = 0, inNis = 0, inRef = 0, nNear = 0, nFar = 0;
  for (int k = 0; k < K; ++k) {
    inNees += (res.nees[k] >= res.neesLo && res.nees[k] <= res.neesHi);
    inRef += (res.neesReference[k] >= res.neesLo && res.neesReference[k] <= res.neesHi);
    res.neesMean += res.nees[k] / K;
    res.referenceMean += res.neesReference[k] / K;
    const double r = rDes(k * cfg.dt);
    if (r < 8.0) {
      res.neesMeanNear += res.nees[k];
      ++nNear;
    }
    if (r > 14.0) {
      res.neesMeanFar += res.nees[k];
      ++nFar;
    }
    if (k > 0) {
      inNis += (res.nis[k] >= res.nisLo && res.nis[k] <= res.nisHi);
      res.nisMean += res.nis[k] / (K - 1);
    }
  }
  for (int j = 0; j < 2; ++j)
    res.manoeuvreProbability[j] /= std::max(1, res.modeSteps[j]);
  res.neesMeanNear /= std::max(1, nNear);
  res.neesMeanFar /= std::max(1, nFar);
  res.neesFractionInside = static_cast<double>(inNees) / K;
  res.referenceFractionInside = static_cast<double>(inRef) / K;
  res.nisFractionInside = static_cast<double>(inNis) / (K - 1);
  return res;
}

FlightResult fly(const vpTargetMotionEstimatorConfig &cfg, const vpSimulatedTarget &target, double duration,
                 unsigned int latency, bool ignoreLatency, unsigned int seed, double sigmaPx, double sigmaR,
                 double neesFrom)
{
  vpCameraSensorModel camera(cfg.cam, 752, 480, cfg.p_BC, 0.0);
  camera.setPixelNoise(sigmaPx);
  camera.setRangeNoise(sigmaR);
  camera.setLatency(latency);
  camera.setSeed(seed);
  vpTargetMotionEstimator est(cfg);
  const Vec3 dStar(3.0, 0.0, 0.0);
  const double kGain = 1.5, g = vpStandardGravity;
  Vec3 pV = eig(target.position(0.0)) - dStar, vPrev = Vec3::Zero();
  std::vector<Mat3> RWBhistory;
  std::vector<Vec3> pVhistory;
  FlightResult res;
  double sp = 0, sv = 0, sr = 0, ss = 0, stdp = 0, stdv = 0, muM = 0, muQ = 0, nees = 0, above = 0;
  int nRaw = 0, nM = 0, nQ = 0, nNees = 0;
  const int K = static_cast<int>(std::lround(duration / cfg.dt));
  for (int k = 0; k < K; ++k) {
    const double t = k * cfg.dt;
    if (k > 0) {
      const Vec3 pRelPrev = eig(target.position(t - cfg.dt)) - pV;
      const Vec3 v = kGain * (pRelPrev - dStar);
      pV += 0.5 * cfg.dt * (vPrev + v);
      vPrev = v;
    }
    const Vec3 pT = eig(target.position(t)), vT = eig(target.velocity(t));
    const Vec3 aT = (eig(target.velocity(t + 1e-3)) - eig(target.velocity(t - 1e-3))) / 2e-3;
    const Vec3 pRel = pT - pV;
    const double yaw = std::atan2(pRel[1], pRel[0]);
    const double aFwd = std::cos(yaw) * aT[0] + std::sin(yaw) * aT[1];
    const double aLeft = -std::sin(yaw) * aT[0] + std::cos(yaw) * aT[1];
    const Attitude att = attitude(yaw, std::atan(aFwd / g), -std::atan(aLeft / g));
    est.propagate(col(vPrev), att.q);
    const vpHomogeneousMatrix wMb(vpTranslationVector(pV[0], pV[1], pV[2]), att.R);
    RWBhistory.push_back(eig(att.R));
    pVhistory.push_back(pV);
    const vpCameraMeasurement m = camera.measure(wMb, col(pT));
    if (m.valid) {
      const unsigned int ago = static_cast<unsigned int>(k - m.stepIndex);
      const Status st = est.update(m.bearing, m.range, ignoreLatency ? 0u : ago);
      res.rejected += (st == vpTargetMotionEstimator::UPDATE_REJECTED_OUTLIER);
      if (t >= 1.0) {
        // Raw converted measurement against the truth of the step it was taken at.
        const Vec3 z = RWBhistory[m.stepIndex] * (eig(cfg.R_BC) * eig(m.bearing) * m.range + eig(cfg.p_BC));
        sr += (z - (eig(target.position(m.stepIndex * cfg.dt)) - pVhistory[m.stepIndex])).squaredNorm();
        ++nRaw;
      }
    }
    if (t >= 1.0 && est.isInitialised()) {
      sp += (eig(est.getRelativePosition()) - pRel).squaredNorm();
      sv += (eig(est.getTargetVelocity()) - vT).squaredNorm();
      ss += vT.squaredNorm();
      const Mat9 P = eig9(est.getCovariance());
      stdp += P.block<3, 3>(0, 0).trace();
      stdv += P.block<3, 3>(3, 3).trace();
      ++res.used;
      if (t >= neesFrom) {
        Eigen::Matrix<double, 6, 1> e6;
        e6 << eig(est.getRelativePosition()) - pRel, eig(est.getTargetVelocity()) - vT;
        const double q = e6.dot(P.topLeftCorner<6, 6>().ldlt().solve(e6));
        nees += q;
        above += q > 16.81;
        ++nNees;
      }
      if (aT.norm() > 2.0) {
        muM += est.getManoeuvreProbability();
        ++nM;
      } else if (aT.norm() < 0.5) {
        muQ += est.getManoeuvreProbability();
        ++nQ;
      }
    }
  }
  res.rmsRaw = std::sqrt(sr / std::max(1, nRaw));
  res.rmsPosition = std::sqrt(sp / res.used);
  res.rmsVelocity = std::sqrt(sv / res.used);
  res.rmsSpeed = std::sqrt(ss / res.used);
  res.meanStdPosition = std::sqrt(stdp / res.used);
  res.meanStdVelocity = std::sqrt(stdv / res.used);
  res.muManoeuvring = nM ? muM / nM : std::nan("");
  res.muQuiet = nQ ? muQ / nQ : std::nan("");
  res.neesMean = nees / std::max(1, nNees);
  res.neesAbove99 = above / std::max(1, nNees);
  return res;
}

void warmUp(vpTargetMotionEstimator &est, int steps)
{
  const vpTargetMotionEstimatorConfig &cfg = est.getConfig();
  std::mt19937_64 rng(3);
  for (int k = 0; k < steps; ++k) {
    const double t = k * cfg.dt;
    const Vec3 pRel(6.0 + std::sin(t), 0.5 * t * t, 0.3 * std::cos(2 * t));
    const Attitude att = attitude(0.1 * t, 0.05, -0.04);
    est.propagate(col(Vec3(0.2, 0.1 * t, 0.0)), att.q);
    const Measurement z = measure(cfg, pRel, att.R, cfg.pixelNoise, cfg.rangeNoise, rng);
    est.update(z.n, z.r);
  }
}

void expectSameEstimate(const vpTargetMotionEstimator &a, const vpTargetMotionEstimator &b, double tol,
                        bool compareModeProbability)
{
  const Vec9 xa = stateOf(a), xb = stateOf(b);
  const Mat9 Pa = eig9(a.getCovariance()), Pb = eig9(b.getCovariance());
  EXPECT_LE((xa - xb).cwiseAbs().maxCoeff(), tol * (1.0 + xa.cwiseAbs().maxCoeff()));
  EXPECT_LE((Pa - Pb).cwiseAbs().maxCoeff(), tol * (1.0 + Pa.cwiseAbs().maxCoeff()));
  if (compareModeProbability) {
    EXPECT_LE(std::fabs(a.getManoeuvreProbability() - b.getManoeuvreProbability()), tol);
  }
}
