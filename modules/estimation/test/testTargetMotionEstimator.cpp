// vpTargetMotionEstimator against independent truths: a Monte-Carlo of the Singer model itself (NEES / NIS
// consistency), the continuous process integrated with fine steps (transition and process noise), the scenario
// targets of visp_quadrotor seen by vpCameraSensorModel (RMS errors), and exact replays for latency, outage, gating,
// initialisation, reset and bad input.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRzyxVector.h>
#include <visp3/estimation/vpTargetMotionEstimator.h>
#include <visp3/quadrotor/vpCameraSensorModel.h>
#include <visp3/quadrotor/vpSimulatedTarget.h>

// Counts heap allocations while g_countAllocations is set, to check that propagate() and update() do not allocate.
// ViSP arrays and Eigen allocate with malloc/realloc and operator new ends in malloc, so the C allocator is
// interposed (glibc's __libc_* entry points); not under AddressSanitizer, which owns the allocator.
static std::atomic<bool> g_countAllocations(false);
static std::atomic<long> g_allocations(0);
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define VP_TEST_COUNT_ALLOCATIONS 1
extern "C" {
void *__libc_malloc(std::size_t);
void *__libc_calloc(std::size_t, std::size_t);
void *__libc_realloc(void *, std::size_t);
void *malloc(std::size_t n)
{
  if (g_countAllocations.load(std::memory_order_relaxed))
    ++g_allocations;
  return __libc_malloc(n);
}
void *calloc(std::size_t n, std::size_t m)
{
  if (g_countAllocations.load(std::memory_order_relaxed))
    ++g_allocations;
  return __libc_calloc(n, m);
}
void *realloc(void *p, std::size_t n)
{
  if (g_countAllocations.load(std::memory_order_relaxed))
    ++g_allocations;
  return __libc_realloc(p, n);
}
}
#endif

namespace {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Status = vpTargetMotionEstimator::vpUpdateStatus;

/*!
  The two-model Singer IMM: a quiet (sigma_a = 0.3 m/s^2) and a manoeuvring (sigmaAcceleration = 6 m/s^2) Singer
  acceleration model, no rest model, harmonic frequencies 0.7 and 1.4 rad/s fixed (used when a test switches to
  MOTION_MANOEUVRE_HARMONIC). The configuration of the tests of the Singer models, the IMM machinery, latency,
  gating and bad input.
*/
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
//! The R x C Eigen copy of a ViSP matrix (indexed A[i][j]).
template <int R, int C, typename M> Eigen::Matrix<double, R, C> eigOf(const M &A)
{
  Eigen::Matrix<double, R, C> E;
  for (unsigned int i = 0; i < R; ++i)
    for (unsigned int j = 0; j < C; ++j)
      E(i, j) = A[i][j];
  return E;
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

//! Vehicle attitude from yaw, pitch, roll (R = Rz Ry Rx), as a ViSP rotation and quaternion.
struct Attitude
{
  vpRotationMatrix R;
  vpQuaternionVector q;
};
Attitude attitude(double yaw, double pitch, double roll)
{
  Attitude a;
  a.R = vpRotationMatrix(vpRzyxVector(yaw, pitch, roll));
  a.q = vpQuaternionVector(a.R);
  return a;
}

// ---------------------------------------------------------------------------------------------------------------
// Chi-square quantiles (Wilson-Hilferty) for the consistency intervals.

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

// ---------------------------------------------------------------------------------------------------------------
// Truth measurement, exactly as vpCameraSensorModel: project, add pixel noise to u and v, multiply the range by
// max(1e-3, 1 + sigma_r N), bearing from the noisy pixel.

struct Measurement
{
  vpColVector n;
  double r = 0.0;
  bool valid = false;
};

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

// ---------------------------------------------------------------------------------------------------------------
// Singer truth: exact discrete sampling, per axis. Transition in closed form, process noise by composite Simpson
// quadrature of q g(s) g(s)^T with g(s) = e^{As} G (written independently of the estimator's Van Loan method).

/*!
  The Singer jerk process per axis, [p, v, a, j] with j' = -j / tau + w (w white, density 2 sigma^2 / tau), simulated
  by Euler-Maruyama on 200 sub-steps per step: an independent truth for the filter's discretisation (Van Loan).
  The jerk is its own state (x holds p, v, a).
*/
struct JerkTruth
{
  double alpha, sigma, T;
  double omega = -1.0; // >= 0: the harmonic model j' = -omega^2 a + w (undamped) instead of the Singer jerk
  Vec3 j = Vec3::Zero();
  JerkTruth(double tau, double sigma_, double T_) : alpha(1.0 / tau), sigma(sigma_), T(T_) {}
  void step(Vec9 &x, std::mt19937_64 &rng)
  {
    std::normal_distribution<double> N(0.0, 1.0);
    const int n = 200;
    const double h = T / n, sq = std::sqrt(2.0 * sigma * sigma * alpha * h);
    for (int i = 0; i < n; ++i)
      for (int ax = 0; ax < 3; ++ax) {
        const double p = x[ax], v = x[3 + ax], a = x[6 + ax], jj = j[ax];
        // Exact for the chain p <- v <- a <- j over h with j held (the truncation error then only comes from j).
        x[ax] = p + v * h + a * h * h / 2 + jj * h * h * h / 6;
        x[3 + ax] = v + a * h + jj * h * h / 2;
        x[6 + ax] = a + jj * h;
        j[ax] = (omega >= 0.0 ? jj - omega * omega * a * h : jj * std::exp(-alpha * h)) + sq * N(rng);
      }
  }
};

struct SingerTruth
{
  Mat3 F, Q, L;
  SingerTruth(double tau, double sigma, double T)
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
  //! One step of the three axes; x = [p(3), v(3), a(3)].
  void step(Vec9 &x, std::mt19937_64 &rng) const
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
};

// ---------------------------------------------------------------------------------------------------------------
// 1. Consistency: Monte-Carlo with the matched model.

//! Camera-frame covariance of the converted measurement for bearing n and range r (the documented model).
Mat3 convertedCovariance(const vpTargetMotionEstimatorConfig &cfg, const Vec3 &n, double r)
{
  const Mat3 Pt = Mat3::Identity() - n * n.transpose();
  Mat3 D = Mat3::Zero();
  D(0, 0) = std::pow(cfg.pixelNoise / cfg.cam.get_px(), 2);
  D(1, 1) = std::pow(cfg.pixelNoise / cfg.cam.get_py(), 2);
  return r * r * n[2] * n[2] * Pt * D * Pt + std::pow(cfg.rangeNoise * r, 2) * n * n.transpose();
}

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

struct ConsistencyResult
{
  std::vector<double> nees, nis, neesReference; // per step, averaged over the runs (nis[0]: initialisation, unused)
  double neesFractionInside = 0.0, nisFractionInside = 0.0, referenceFractionInside = 0.0;
  double neesLo = 0.0, neesHi = 0.0, nisLo = 0.0, nisHi = 0.0;
  double neesMean = 0.0, nisMean = 0.0, referenceMean = 0.0;
  double neesMeanNear = 0.0, neesMeanFar = 0.0; // steps with desired range < 8 m / > 14 m
  int rejected = 0, reinitialised = 0;
  double modeFraction = 0.0;                   // fraction of the steps the truth is in the manoeuvring mode
  double manoeuvreProbability[2] = {0.0, 0.0}; // mean getManoeuvreProbability() while the truth is in mode 0 / 1
  int modeSteps[2] = {0, 0};
};

/*!
  M runs of K steps. Truth target: Singer with the configuration's tau and sigma_a, initial v and a drawn from the
  priors. Vehicle: follows the target at the desired relative position d(t) = r_d(t) (cos psi_d, sin psi_d, 0) with
  r_d sweeping 2 -> 20 -> 2 m over the run (feed-forward v_T + d_dot, gain 1/s), yaw towards the target, pitch and
  roll oscillating by 0.15 rad; its position integrates v_W with the trapezoid plus an input noise of std
  velocityNoise dt per step (the filter's input model). Measurements as vpCameraSensorModel, every step.
*/
ConsistencyResult runConsistency(const vpTargetMotionEstimatorConfig &cfg, int M, int K, double sigmaPx, double sigmaR,
                                 unsigned int seed, bool switchingTruth = false, JerkTruth *jerkTruth = nullptr)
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

// ---------------------------------------------------------------------------------------------------------------
// Scenario flights: a target of visp_quadrotor seen by vpCameraSensorModel from a vehicle following behind.

struct FlightResult
{
  double rmsPosition = 0.0, rmsVelocity = 0.0, rmsRaw = 0.0, rmsSpeed = 0.0;
  double meanStdPosition = 0.0, meanStdVelocity = 0.0; // filter-reported sqrt(mean trace): comparable to the RMS
  double muManoeuvring = 0.0, muQuiet = 0.0;           // mean manoeuvre probability where |a_T| > 2 m/s^2 / < 0.5 m/s^2
  //! NEES of [p, v_T] (6 dof) after the first \e neesFrom seconds: mean and fraction of the steps above the 99 %
  //! quantile of chi-square(6), 16.81.
  double neesMean = 0.0, neesAbove99 = 0.0;
  int used = 0, rejected = 0;
};

/*!
  Vehicle kinematics: v_W = k (p_T - p_V - d*) with d* = (3, 0, 0) m (3 m behind along x), k = 1.5 /s (it lags a
  moving target by v_T / k), its position integrated with the trapezoid (so the filter's input is exact), yaw towards
  the target, pitch and roll from the target's acceleration (a quadrotor tilts to accelerate: pitch = atan(a_fwd /
  g), roll = -atan(a_left / g)). Measurements from vpCameraSensorModel (752 x 480, invalid when out of the image),
  fused with their latency (or with stepsAgo = 0 when ignoreLatency). Errors accumulated after the first second.
*/
FlightResult fly(const vpTargetMotionEstimatorConfig &cfg, const vpSimulatedTarget &target, double duration,
                 unsigned int latency, bool ignoreLatency, unsigned int seed, double sigmaPx = 1.0,
                 double sigmaR = 0.03, double neesFrom = 1.0)
{
  vpCameraSensorModel camera(cfg.cam, 752, 480, cfg.p_BC, 0.0);
  camera.setPixelNoise(sigmaPx);
  camera.setRangeNoise(sigmaR);
  camera.setLatency(latency);
  camera.setSeed(seed);
  vpTargetMotionEstimator est(cfg);
  const Vec3 dStar(3.0, 0.0, 0.0);
  const double kGain = 1.5, g = 9.81;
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
} // namespace

// ---------------------------------------------------------------------------------------------------------------

TEST(TargetMotionEstimator, ChiSquareQuantilesMatchTables)
{
  EXPECT_NEAR(normalQuantile(0.975), 1.959964, 1e-6);
  EXPECT_NEAR(normalQuantile(0.999), 3.090232, 1e-6);
  // Tabulated chi-square quantiles; Wilson-Hilferty is within 1 % from 10 dof (the intervals use >= 150 dof).
  const struct
  {
    double p, dof, value;
  } table[] = {{0.025, 10, 3.247},    {0.975, 10, 20.483},   {0.025, 100, 74.222}, {0.975, 100, 129.561},
               {0.025, 500, 439.936}, {0.975, 500, 563.852}, {0.999, 30, 59.703},  {0.5, 50, 49.335}};
  for (const auto &row : table)
    EXPECT_NEAR(chiSquareQuantile(row.p, row.dof), row.value, 0.01 * row.value) << row.p << " " << row.dof;
}

TEST(TargetMotionEstimator, ConsistentOnTheMatchedModel)
{
  const int M = 100, K = 200; // 10 s runs, range sweeping 2 -> 20 -> 2 m
  const struct
  {
    const char *name;
    double sigmaPx, sigmaR;
  } levels[] = {{"worst", 1.7, 0.088}, {"mild", 0.5, 0.01}};
  for (const auto &level : levels) {
    vpTargetMotionEstimatorConfig cfg = singerImmConfig();
    cfg.interactingModels = false; // the single Singer filter on its own model
    cfg.sigmaAcceleration = 3.0;
    cfg.pixelNoise = level.sigmaPx;
    cfg.rangeNoise = level.sigmaR;
    const ConsistencyResult r = runConsistency(cfg, M, K, level.sigmaPx, level.sigmaR, 7u);
    std::printf("[consistency %s: sigma_px %.2f, sigma_r %.3f, M %d runs, K %d steps] NEES (9 dof): mean %.2f, "
                "95%% band [%.2f, %.2f], inside at %.1f %% of the steps; mean %.2f where r < 8 m, %.2f where r > 14 m "
                "| NIS (3 dof): mean %.2f, band [%.2f, %.2f], inside at %.1f %% | gated %d, re-initialised %d of %d "
                "| textbook converted-measurement KF (R at the measured point): NEES mean %.2f, inside at %.1f %%\n",
                level.name, level.sigmaPx, level.sigmaR, M, K, r.neesMean, r.neesLo, r.neesHi,
                100.0 * r.neesFractionInside, r.neesMeanNear, r.neesMeanFar, r.nisMean, r.nisLo, r.nisHi,
                100.0 * r.nisFractionInside, r.rejected, r.reinitialised, M * (K - 1), r.referenceMean,
                100.0 * r.referenceFractionInside);
    EXPECT_GE(r.neesFractionInside, 0.9) << level.name;
    EXPECT_GE(r.nisFractionInside, 0.9) << level.name;
    // The estimator's covariance choices are never worse than the textbook filter on the same data.
    EXPECT_LE(std::fabs(r.neesMean - 9.0), std::fabs(r.referenceMean - 9.0) + 0.1) << level.name;
  }
}

//! Prints \p r and checks a single-model filter on its matched model: the per-step NEES and NIS inside their 95 %
//! bands at >= 90 % of the steps, the mean NEES within 0.6 of its 9 degrees of freedom.
void expectConsistentSingleModel(const char *label, int M, int K, const ConsistencyResult &r)
{
  std::printf("[%s, M %d, K %d] NEES (9 dof): mean %.2f, band [%.2f, %.2f], inside at %.1f %% | NIS (3 dof): mean "
              "%.2f, band [%.2f, %.2f], inside at %.1f %% | gated %d\n",
              label, M, K, r.neesMean, r.neesLo, r.neesHi, 100.0 * r.neesFractionInside, r.nisMean, r.nisLo, r.nisHi,
              100.0 * r.nisFractionInside, r.rejected);
  EXPECT_GE(r.neesFractionInside, 0.9);
  EXPECT_GE(r.nisFractionInside, 0.9);
  EXPECT_NEAR(r.neesMean, 9.0, 0.6);
}

TEST(TargetMotionEstimator, JerkModelConsistentOnItsMatchedModel)
{
  // The Singer jerk model on a Monte-Carlo of its own continuous process (Euler-Maruyama): NEES of [p, v_T, a_T]
  // (the jerk is not observable through getCovariance(); a consistent 12-state filter has a consistent marginal).
  const int M = 100, K = 200;
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  cfg.interactingModels = false;
  cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_SINGER_JERK;
  cfg.sigmaJerk = 5.0;
  cfg.pixelNoise = 1.0;
  cfg.rangeNoise = 0.03;
  JerkTruth truth(cfg.tau, cfg.sigmaJerk, cfg.dt);
  const ConsistencyResult r = runConsistency(cfg, M, K, cfg.pixelNoise, cfg.rangeNoise, 11u, false, &truth);
  expectConsistentSingleModel("jerk model consistency: 1 px, 3 %", M, K, r);
}

TEST(TargetMotionEstimator, HarmonicModelConsistentOnItsMatchedModel)
{
  // One harmonic-acceleration model (a'' = -omega^2 a + w) on a Monte-Carlo of its own continuous process
  // (Euler-Maruyama, 200 sub-steps): NEES of [p, v_T, a_T] and NIS inside their 95 % bands.
  const int M = 100, K = 200;
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  cfg.interactingModels = false;
  cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  cfg.manoeuvreFrequencies = {1.5};
  cfg.sigmaJerkHarmonic = 3.0;
  cfg.pixelNoise = 1.0;
  cfg.rangeNoise = 0.03;
  JerkTruth truth(cfg.tau, cfg.sigmaJerkHarmonic, cfg.dt);
  truth.omega = cfg.manoeuvreFrequencies[0];
  const ConsistencyResult r = runConsistency(cfg, M, K, cfg.pixelNoise, cfg.rangeNoise, 13u, false, &truth);
  expectConsistentSingleModel("harmonic model consistency: omega 1.5 rad/s, 1 px, 3 %", M, K, r);
}

/*!
  RMS error of the 1 s prediction of the target's displacement against the truth: \p target seen through
  vpCameraSensorModel (0.5 px, 1 % of the range) from a follower 3 m behind, over 20 s, errors from t = 3 s.
*/
double predictionError(const vpTargetMotionEstimatorConfig &cfg, const vpSimulatedTarget &target,
                       double *meanFrequency = nullptr)
{
  vpCameraSensorModel camera(cfg.cam, 752, 480, cfg.p_BC, 0.0);
  camera.setPixelNoise(0.5);
  camera.setRangeNoise(0.01);
  camera.setSeed(5);
  vpTargetMotionEstimator est(cfg);
  const Vec3 dStar(3.0, 0.0, 0.0);
  Vec3 pV = eig(target.position(0.0)) - dStar, vPrev = Vec3::Zero();
  double se = 0.0, sw = 0.0;
  int n = 0, nw = 0;
  const int K = 400, H = 20;
  for (int k = 0; k < K; ++k) {
    const double t = k * cfg.dt;
    if (k > 0) {
      const Vec3 v = 1.5 * (eig(target.position(t - cfg.dt)) - pV - dStar);
      pV += 0.5 * cfg.dt * (vPrev + v);
      vPrev = v;
    }
    const Vec3 pRel = eig(target.position(t)) - pV;
    const Attitude att = attitude(std::atan2(pRel[1], pRel[0]), 0.0, 0.0);
    est.propagate(col(vPrev), att.q);
    const vpCameraMeasurement m = camera.measure(vpHomogeneousMatrix(vpTranslationVector(pV[0], pV[1], pV[2]), att.R),
                                                 col(eig(target.position(t))));
    if (m.valid)
      est.update(m.bearing, m.range);
    if (t >= 3.0 && est.isInitialised()) {
      const vpMatrix D = est.predictTargetMotion(H, cfg.dt);
      const Vec3 dTrue = eig(target.position(t + H * cfg.dt)) - eig(target.position(t));
      se += (Vec3(D[H][0], D[H][1], D[H][2]) - dTrue).squaredNorm();
      ++n;
    }
    if (t >= 15.0) {
      sw += est.getManoeuvreFrequency();
      ++nw;
    }
  }
  if (meanFrequency)
    *meanFrequency = sw / std::max(1, nw);
  return std::sqrt(se / n);
}

//! The gate (1.5 m, 2 m/s: a reversal every 2.4 s, 1.33 rad/s) and the S path (3 m, period 4 s: 1.57 rad/s).
const vpSimulatedTarget kManoeuvringTargets[] = {vpSimulatedTarget::gate(vpColVector({10, 0, 1}), 1.5, 2.0, 0.0, 0.0),
                                                 vpSimulatedTarget::sPath(vpColVector({10, 0, 1}), 3.6, 3.0, 4.0, 0.0)};
const char *kManoeuvringTargetNames[] = {"gate", "S path"};

TEST(TargetMotionEstimator, JerkModelPredictsAReversingTargetBetter)
{
  // Jerk IMM vs the default acceleration IMM.
  for (int ti = 0; ti < 2; ++ti) {
    vpTargetMotionEstimatorConfig acc = singerImmConfig(), jerk = singerImmConfig();
    jerk.motionModel = vpTargetMotionEstimatorConfig::MOTION_SINGER_JERK;
    const double err[2] = {predictionError(acc, kManoeuvringTargets[ti]),
                           predictionError(jerk, kManoeuvringTargets[ti])};
    std::printf("[%s, 0.5 px / 1 %%] RMS error of the 1 s displacement prediction: acceleration IMM %.3f m, jerk IMM "
                "%.3f m\n",
                kManoeuvringTargetNames[ti], err[0], err[1]);
    // Measured: gate 1.21 -> 0.88 m, S path 1.95 -> 1.84 m (its 11.6 m/s^3 of jerk exceeds sigmaJerk).
    EXPECT_LT(err[1], (ti == 0 ? 0.8 : 1.0) * err[0]) << kManoeuvringTargetNames[ti];
  }
}

TEST(TargetMotionEstimator, HarmonicBankPredictsReversingAndWeavingTargetsBest)
{
  // The bank of harmonic models (0.7, 1.4 rad/s: neither at the targets' own frequencies) against the Singer jerk IMM
  // and the acceleration IMM, all with the quiet model of 2 m/s^2 that the flight adapter uses.
  for (int ti = 0; ti < 2; ++ti) {
    vpTargetMotionEstimatorConfig cfg[3] = {singerImmConfig(), singerImmConfig(), singerImmConfig()};
    cfg[1].motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_JERK;
    cfg[2].motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
    double err[3];
    for (int m = 0; m < 3; ++m) {
      cfg[m].sigmaAccelerationQuiet = 2.0;
      err[m] = predictionError(cfg[m], kManoeuvringTargets[ti]);
    }
    std::printf("[%s, 0.5 px / 1 %%, quiet model 2 m/s^2] RMS error of the 1 s displacement prediction: acceleration "
                "IMM %.3f m, jerk IMM %.3f m, harmonic IMM %.3f m\n",
                kManoeuvringTargetNames[ti], err[0], err[1], err[2]);
    EXPECT_LT(err[2], 0.6 * err[1]) << kManoeuvringTargetNames[ti];
    EXPECT_LT(err[2], 0.6 * err[0]) << kManoeuvringTargetNames[ti];
  }
}

TEST(TargetMotionEstimator, AdaptiveFrequencyFindsTheTargetsFrequency)
{
  // One harmonic model that follows the frequency (from 1 rad/s) against the fixed bank (0.7, 1.4 rad/s), with the
  // flight adapter's quiet model; gates of 1.2 m at 0.8, 1.33 and 2.2 rad/s (peak speed = omega x amplitude) and the
  // S path (1.57 rad/s laterally, 3.6 m/s forward); 0.5 px / 1 %, 20 s, the frequency averaged over the last 5 s.
  const struct
  {
    const char *name;
    double omega;
    vpSimulatedTarget target;
  } targets[] = {{"gate 0.8 rad/s", 0.8, vpSimulatedTarget::gate(vpColVector({10, 0, 1}), 1.2, 0.96, 0.0, 0.0)},
                 {"gate 1.33 rad/s", 1.33, vpSimulatedTarget::gate(vpColVector({10, 0, 1}), 1.2, 1.6, 0.0, 0.0)},
                 {"gate 2.2 rad/s", 2.2, vpSimulatedTarget::gate(vpColVector({10, 0, 1}), 1.2, 2.64, 0.0, 0.0)},
                 {"S path 1.57 rad/s", 2.0 * M_PI / 4.0, kManoeuvringTargets[1]}};
  for (const auto &tg : targets) {
    vpTargetMotionEstimatorConfig bank = singerImmConfig(), adaptive = singerImmConfig();
    bank.motionModel = adaptive.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
    bank.sigmaAccelerationQuiet = adaptive.sigmaAccelerationQuiet = 2.0;
    adaptive.adaptiveFrequency = true;
    adaptive.manoeuvreFrequencies = {1.0};
    double w = 0.0;
    const double errBank = predictionError(bank, tg.target);
    const double errAdaptive = predictionError(adaptive, tg.target, &w);
    std::printf("[%s, 0.5 px / 1 %%] estimated frequency %.3f rad/s; RMS error of the 1 s displacement prediction: "
                "bank 0.7, 1.4 rad/s %.3f m, adaptive %.3f m\n",
                tg.name, w, errBank, errAdaptive);
    EXPECT_NEAR(w / tg.omega, 1.0, 0.1) << tg.name;
    EXPECT_LT(errAdaptive, errBank) << tg.name;
  }
}

//! Integrates dx/dt = A x - [v_W(t); 0; 0] and dP/dt = A P + P A^T + G q G^T (per axis, A the Singer matrix) over T
//! with RK4 and n steps, v_W linear between v0 and v1.
void integrateSinger(double tau, double sigma, double T, const Vec3 &v0, const Vec3 &v1, int n, Vec9 &x, Mat9 &P)
{
  Mat9 A = Mat9::Zero();
  A.block<3, 3>(0, 3).setIdentity();
  A.block<3, 3>(3, 6).setIdentity();
  A.block<3, 3>(6, 6) = -Mat3::Identity() / tau;
  Mat9 Qc = Mat9::Zero();
  Qc.block<3, 3>(6, 6) = 2.0 * sigma * sigma / tau * Mat3::Identity();
  auto fx = [&](double t, const Vec9 &s) {
    Vec9 d = A * s;
    d.head<3>() -= v0 + (v1 - v0) * (t / T);
    return d;
  };
  auto fP = [&](const Mat9 &S) -> Mat9 { return A * S + S * A.transpose() + Qc; };
  const double h = T / n;
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    const Vec9 k1 = fx(t, x), k2 = fx(t + h / 2, x + h / 2 * k1), k3 = fx(t + h / 2, x + h / 2 * k2),
               k4 = fx(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const Mat9 l1 = fP(P), l2 = fP(P + h / 2 * l1), l3 = fP(P + h / 2 * l2), l4 = fP(P + h * l3);
    P += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
  }
}

//! Feeds \p est a few measurements of a target accelerating along a curve so that x and P are full.
void warmUp(vpTargetMotionEstimator &est, int steps = 30)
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

TEST(TargetMotionEstimator, PropagationEqualsTheContinuousModelIntegrated)
{
  // Transition, input and process noise against RK4 on the mean and the covariance (Lyapunov) ODE; tau from much
  // shorter than dt (alpha dt = 5) to nearly constant acceleration.
  const struct
  {
    double tau, sigma, dt;
  } cases[] = {{1.0, 3.0, 0.05}, {0.01, 3.0, 0.05}, {1000.0, 0.5, 0.05}, {2.0, 1.0, 0.5}};
  for (const auto &c : cases) {
    vpTargetMotionEstimatorConfig cfg = singerImmConfig();
    cfg.interactingModels = false; // one Singer model (the IMM's models are each this, see the IMM tests)
    cfg.tau = c.tau;
    cfg.sigmaAcceleration = c.sigma;
    cfg.dt = c.dt;
    cfg.velocityNoise = 0.0;
    cfg.gateThreshold = std::numeric_limits<double>::infinity();
    vpTargetMotionEstimator est(cfg);
    warmUp(est);
    Vec9 x = stateOf(est);
    Mat9 P = eig9(est.getCovariance());
    const Vec3 v0 = Vec3(0.2, 0.1 * 29 * cfg.dt, 0.0), v1(-1.0, 2.0, 0.5);
    est.propagate(col(v1), attitude(0, 0, 0).q);
    integrateSinger(c.tau, c.sigma, c.dt, v0, v1, 4000, x, P);
    const Vec9 xe = stateOf(est);
    const Mat9 Pe = eig9(est.getCovariance());
    for (int i = 0; i < 9; ++i) {
      EXPECT_NEAR(xe[i], x[i], 1e-9 * (1.0 + std::fabs(x[i]))) << "tau " << c.tau << " x" << i;
      for (int j = 0; j < 9; ++j)
        EXPECT_NEAR(Pe(i, j), P(i, j), 1e-9 * std::sqrt(P(i, i) * P(j, j))) << "tau " << c.tau << " P" << i << j;
    }
  }
  // The input noise adds velocityNoise^2 dt^2 to the position block only.
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  cfg.interactingModels = false;
  cfg.velocityNoise = 0.0;
  vpTargetMotionEstimator a(cfg);
  cfg.velocityNoise = 0.4;
  vpTargetMotionEstimator b(cfg);
  warmUp(a, 1);
  warmUp(b, 1);
  a.propagate(col(Vec3(1, 2, 3)), attitude(0, 0, 0).q);
  b.propagate(col(Vec3(1, 2, 3)), attitude(0, 0, 0).q);
  const Mat9 D = eig9(b.getCovariance()) - eig9(a.getCovariance());
  Mat9 expected = Mat9::Zero();
  expected.block<3, 3>(0, 0) = 0.4 * 0.4 * cfg.dt * cfg.dt * Mat3::Identity();
  EXPECT_LT((D - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(TargetMotionEstimator, ProcessNoiseMatchesMonteCarloOfTheContinuousProcess)
{
  // Start from a (numerically) known state: tiny measurement noise and zero prior stds, so that the covariance
  // after one propagate() is Q. The truth: Euler-Maruyama of the continuous Singer SDE with 500 sub-steps.
  for (double tau : {1.0, 0.02}) {
    vpTargetMotionEstimatorConfig cfg = singerImmConfig();
    cfg.interactingModels = false;
    cfg.tau = tau;
    cfg.pixelNoise = 1e-6;
    cfg.rangeNoise = 1e-9;
    cfg.velocityNoise = 0.0;
    cfg.initialVelocityStd = 0.0;
    cfg.initialAccelerationStd = 0.0;
    vpTargetMotionEstimator est(cfg);
    const Attitude att = attitude(0, 0, 0);
    est.propagate(col(Vec3::Zero()), att.q);
    ASSERT_EQ(est.update(col(Vec3(0, 0, 1)), 5.0), vpTargetMotionEstimator::UPDATE_INITIALISED);
    est.propagate(col(Vec3::Zero()), att.q);
    const Mat9 Q = eig9(est.getCovariance());
    const Vec9 x0 = Vec9::Zero(); // the covariance does not depend on the mean
    const int runs = 10000, sub = 500;
    const double h = cfg.dt / sub, q = 2.0 * cfg.sigmaAcceleration * cfg.sigmaAcceleration / tau;
    std::mt19937_64 rng(11);
    std::normal_distribution<double> N(0.0, 1.0);
    Mat9 S = Mat9::Zero();
    for (int m = 0; m < runs; ++m) {
      Vec9 x = x0;
      for (int i = 0; i < sub; ++i) {
        const Vec9 xp = x;
        for (int ax = 0; ax < 3; ++ax) {
          x[ax] += h * xp[3 + ax];
          x[3 + ax] += h * xp[6 + ax];
          x[6 + ax] += -h * xp[6 + ax] / tau + std::sqrt(q * h) * N(rng);
        }
      }
      S += x * x.transpose() / runs;
    }
    // Sample-covariance standard error sqrt((Q_ii Q_jj + Q_ij^2) / runs); 5 of them.
    int checked = 0;
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j) {
        const double se = std::sqrt((Q(i, i) * Q(j, j) + Q(i, j) * Q(i, j)) / runs);
        EXPECT_NEAR(S(i, j), Q(i, j), 5.0 * se) << "tau " << tau << " Q" << i << j;
        ++checked;
      }
    std::printf("[process noise, tau %.2f] Q_pp %.4e (MC %.4e), Q_pv %.4e (MC %.4e), Q_vv %.4e (MC %.4e), Q_aa "
                "%.4e (MC %.4e), %d elements within 5 standard errors\n",
                tau, Q(0, 0), S(0, 0), Q(0, 3), S(0, 3), Q(3, 3), S(3, 3), Q(6, 6), S(6, 6), checked);
  }
}

TEST(TargetMotionEstimator, AccuracyOnTheScenarioTargets)
{
  // Vehicle following 3 m behind, 1 px / 3 % noise, 20 s, errors after the first second.
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  vpColVector p0(3, 0.0);
  p0[2] = 1.0;
  vpColVector v(3, 0.0);
  const struct
  {
    const char *name;
    vpSimulatedTarget target;
  } targets[] = {{"stationary", vpSimulatedTarget::stationary(p0)},
                 {"constant velocity", vpSimulatedTarget::sPath(p0, 2.0, 0.0, 4.0, 0.0)},
                 {"sPath", vpSimulatedTarget::sPath(p0, 3.6, 3.0, 4.0, 1.0)},
                 {"gate", vpSimulatedTarget::gate(p0, 1.5, 2.0)}};
  unsigned int seed = 5;
  for (const auto &tg : targets) {
    const FlightResult r = fly(cfg, tg.target, 20.0, 0, false, seed++);
    std::printf("[accuracy %s] RMS position %.3f m (raw measurement %.3f m, filter std %.3f m), RMS velocity %.3f "
                "m/s (filter std %.3f m/s, target RMS speed %.2f m/s), gated %d, %d steps\n",
                tg.name, r.rmsPosition, r.rmsRaw, r.meanStdPosition, r.rmsVelocity, r.meanStdVelocity, r.rmsSpeed,
                r.rejected, r.used);
    // Bounds: filtering must beat the raw converted measurement; and the actual error must stay within twice the
    // filter's own std (equal for a matched model; the factor 2 covers the deterministic manoeuvres: the S path's
    // lateral acceleration peaks at 7.4 m/s^2, 2.5 sigma_a).
    EXPECT_LT(r.rmsPosition, r.rmsRaw) << tg.name;
    EXPECT_LT(r.rmsPosition, 2.0 * r.meanStdPosition) << tg.name;
    EXPECT_LT(r.rmsVelocity, 2.0 * r.meanStdVelocity) << tg.name;
  }
  // Tuning trade-off (printed only): a calmer acceleration model smooths the velocity, and lags on the S path.
  vpTargetMotionEstimatorConfig calm = singerImmConfig();
  calm.interactingModels = false;
  calm.sigmaAcceleration = 1.0;
  const FlightResult c1 = fly(calm, vpSimulatedTarget::sPath(p0, 2.0, 0.0, 4.0, 0.0), 20.0, 0, false, 6u);
  const FlightResult c2 = fly(calm, vpSimulatedTarget::sPath(p0, 3.6, 3.0, 4.0, 1.0), 20.0, 0, false, 7u);
  std::printf("[accuracy sigma_a = 1 m/s^2] constant velocity: RMS position %.3f m, velocity %.3f m/s; sPath: RMS "
              "position %.3f m, velocity %.3f m/s, gated %d\n",
              c1.rmsPosition, c1.rmsVelocity, c2.rmsPosition, c2.rmsVelocity, c2.rejected);
}

// ---------------------------------------------------------------------------------------------------------------
// Exact replays.

//! Everything observable through the getters, to compare the estimator before and after a call.
struct Snapshot
{
  bool initialised, trustworthy;
  Vec9 x;
  Mat9 P;
  double nis, positionStd, manoeuvre;
  unsigned int outliers, updates, stepsSince;
  explicit Snapshot(const vpTargetMotionEstimator &e)
      : initialised(e.isInitialised()), trustworthy(e.isTrustworthy()), x(stateOf(e)), P(eig9(e.getCovariance())),
        nis(e.getLastNIS()), positionStd(e.getPositionStd()), manoeuvre(e.getManoeuvreProbability()),
        outliers(e.getOutlierCount()), updates(e.getUpdateCount()), stepsSince(e.getStepsSinceUpdate())
  {
  }
  bool operator==(const Snapshot &o) const
  {
    return initialised == o.initialised && trustworthy == o.trustworthy && x == o.x && P == o.P && nis == o.nis &&
           (positionStd == o.positionStd || (std::isinf(positionStd) && std::isinf(o.positionStd))) &&
           manoeuvre == o.manoeuvre && outliers == o.outliers && updates == o.updates && stepsSince == o.stepsSince;
  }
};

//! A scripted flight: vehicle velocity and attitude per step, and a target at pRel(k) (relative, world).
struct Script
{
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  std::mt19937_64 rng{21};
  Vec3 v(int k) const { return Vec3(0.5 + 0.1 * std::sin(0.2 * k), 0.3 * std::cos(0.1 * k), 0.05); }
  Attitude att(int k) const
  {
    return attitude(0.3 * std::sin(0.02 * k), 0.1 * std::sin(0.3 * k), -0.08 * std::cos(0.25 * k));
  }
  Vec3 pRel(int k) const { return Vec3(5.0 + 0.05 * k, 0.5 * std::sin(0.1 * k), 0.2 * std::cos(0.07 * k)); }
  Measurement meas(int k) { return measure(cfg, pRel(k), att(k).R, cfg.pixelNoise, cfg.rangeNoise, rng); }
  void propagate(vpTargetMotionEstimator &e, int k) const { e.propagate(col(v(k)), att(k).q); }
};

void expectSameEstimate(const vpTargetMotionEstimator &a, const vpTargetMotionEstimator &b, double tol,
                        bool compareModeProbability = true)
{
  const Vec9 xa = stateOf(a), xb = stateOf(b);
  const Mat9 Pa = eig9(a.getCovariance()), Pb = eig9(b.getCovariance());
  EXPECT_LE((xa - xb).cwiseAbs().maxCoeff(), tol * (1.0 + xa.cwiseAbs().maxCoeff()));
  EXPECT_LE((Pa - Pb).cwiseAbs().maxCoeff(), tol * (1.0 + Pa.cwiseAbs().maxCoeff()));
  if (compareModeProbability) {
    EXPECT_LE(std::fabs(a.getManoeuvreProbability() - b.getManoeuvreProbability()), tol);
  }
}

TEST(TargetMotionEstimator, DelayedMeasurementEqualsFusingItOnTime)
{
  for (bool imm : {true, false})
    for (unsigned int L : {1u, 3u, 20u}) {
      Script s;
      s.cfg.interactingModels = imm;
      vpTargetMotionEstimator onTime(s.cfg), delayed(s.cfg);
      std::vector<Measurement> z;
      for (int k = 0; k < 60; ++k)
        z.push_back(s.meas(k));
      int k = 0;
      for (; k < 30; ++k) { // same history for both
        s.propagate(onTime, k);
        s.propagate(delayed, k);
        onTime.update(z[k].n, z[k].r);
        delayed.update(z[k].n, z[k].r);
      }
      // Step 30: on time, the measurement is fused at once; delayed, it arrives L steps later.
      s.propagate(onTime, k);
      s.propagate(delayed, k);
      const Status st0 = onTime.update(z[k].n, z[k].r);
      for (unsigned int i = 1; i <= L; ++i) {
        s.propagate(onTime, k + static_cast<int>(i));
        s.propagate(delayed, k + static_cast<int>(i));
      }
      const Status st1 = delayed.update(z[k].n, z[k].r, L);
      EXPECT_EQ(st0, st1);
      EXPECT_NEAR(onTime.getLastNIS(), delayed.getLastNIS(), 1e-9);
      EXPECT_EQ(delayed.getStepsSinceUpdate(), L);
      expectSameEstimate(onTime, delayed, 1e-9);
      // And the two keep agreeing on later measurements.
      for (k = 31 + static_cast<int>(L); k < 60; ++k) {
        s.propagate(onTime, k);
        s.propagate(delayed, k);
        onTime.update(z[k].n, z[k].r);
        delayed.update(z[k].n, z[k].r);
      }
      expectSameEstimate(onTime, delayed, 1e-9);
    }
  // A delayed first measurement initialises at its own time.
  Script s;
  vpTargetMotionEstimator onTime(s.cfg), delayed(s.cfg);
  const Measurement z0 = s.meas(2);
  for (int k = 0; k < 3; ++k) {
    s.propagate(onTime, k);
    s.propagate(delayed, k);
  }
  EXPECT_EQ(onTime.update(z0.n, z0.r), vpTargetMotionEstimator::UPDATE_INITIALISED);
  for (int k = 3; k < 7; ++k) {
    s.propagate(onTime, k);
    s.propagate(delayed, k);
  }
  EXPECT_EQ(delayed.update(z0.n, z0.r, 4), vpTargetMotionEstimator::UPDATE_INITIALISED);
  expectSameEstimate(onTime, delayed, 1e-12);
}

TEST(TargetMotionEstimator, IgnoringLatencyIsWorseOnAMovingTarget)
{
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  vpColVector p0(3, 0.0);
  p0[2] = 1.0;
  for (const vpSimulatedTarget &target :
       {vpSimulatedTarget::sPath(p0, 3.6, 3.0, 4.0, 1.0), vpSimulatedTarget::gate(p0, 1.5, 2.0)}) {
    const FlightResult withLatency = fly(cfg, target, 20.0, 3, false, 9u);
    const FlightResult ignored = fly(cfg, target, 20.0, 3, true, 9u);
    std::printf("[latency 3 steps, %s] RMS position %.3f m fused at their time vs %.3f m fused as current; RMS "
                "velocity %.3f vs %.3f m/s\n",
                target.getMotion() == vpSimulatedTarget::S_PATH ? "sPath" : "gate", withLatency.rmsPosition,
                ignored.rmsPosition, withLatency.rmsVelocity, ignored.rmsVelocity);
    EXPECT_LT(withLatency.rmsPosition, 0.7 * ignored.rmsPosition);
  }
}

TEST(TargetMotionEstimator, OutageGrowsTheUncertaintyUntilUntrustworthy)
{
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  for (int k = 0; k < 40; ++k) {
    s.propagate(e, k);
    const Measurement z = s.meas(k);
    e.update(z.n, z.r);
  }
  ASSERT_TRUE(e.isTrustworthy());
  EXPECT_EQ(e.getStepsSinceUpdate(), 0u);
  double prev = e.getPositionStd();
  int untrustworthyAt = -1;
  for (int i = 1; i <= 60; ++i) {
    s.propagate(e, 40 + i);
    EXPECT_EQ(e.getStepsSinceUpdate(), static_cast<unsigned int>(i));
    const double sd = e.getPositionStd();
    EXPECT_GT(sd, prev) << "step " << i;
    prev = sd;
    if (untrustworthyAt < 0 && !e.isTrustworthy())
      untrustworthyAt = i;
    const double range = std::sqrt(e.getRelativePosition().sumSquare());
    EXPECT_EQ(e.isTrustworthy(), sd <= std::max(s.cfg.maxPositionStd, s.cfg.maxRelativePositionStd * range));
    EXPECT_TRUE(e.isInitialised());
  }
  std::printf("[outage] position std %.3f m after 3 s without measurement; untrustworthy (> %.1f m) after %d steps\n",
              prev, s.cfg.maxPositionStd, untrustworthyAt);
  EXPECT_GT(untrustworthyAt, 1);
  // A measurement after the outage is accepted and brings the std back down.
  const Measurement z = s.meas(100);
  EXPECT_EQ(e.update(z.n, z.r), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  EXPECT_LT(e.getPositionStd(), 0.5 * prev);
}

//! Bearing and range of a world relative position \p pRel seen with attitude \p R (noise free).
Measurement exact(const vpTargetMotionEstimatorConfig &cfg, const Vec3 &pRel, const vpRotationMatrix &R)
{
  std::mt19937_64 rng(0);
  return measure(cfg, pRel, R, 0.0, 0.0, rng);
}

TEST(TargetMotionEstimator, OutliersAreGatedThenTheTrackRestarts)
{
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  int k = 0;
  for (; k < 40; ++k) {
    s.propagate(e, k);
    const Measurement z = s.meas(k);
    e.update(z.n, z.r);
  }
  // One 5 m jump: rejected, counted, the state untouched; the next good measurement is accepted.
  s.propagate(e, k);
  const Snapshot before(e);
  const Measurement jump = exact(s.cfg, s.pRel(k) + Vec3(0, 5, 0), s.att(k).R);
  EXPECT_EQ(e.update(jump.n, jump.r), vpTargetMotionEstimator::UPDATE_REJECTED_OUTLIER);
  EXPECT_EQ(e.getOutlierCount(), 1u);
  EXPECT_GT(e.getLastNIS(), s.cfg.gateThreshold);
  EXPECT_EQ(stateOf(e), before.x);
  EXPECT_EQ(eig9(e.getCovariance()), before.P);
  EXPECT_EQ(e.getUpdateCount(), before.updates);
  const Measurement good = s.meas(k);
  EXPECT_EQ(e.update(good.n, good.r), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  // The target jumps for good: maxConsecutiveOutliers rejections, then the next measurement restarts the track.
  const unsigned int updates = e.getUpdateCount();
  for (unsigned int i = 0; i <= s.cfg.maxConsecutiveOutliers; ++i) {
    ++k;
    s.propagate(e, k);
    const Measurement z = exact(s.cfg, s.pRel(k) + Vec3(0, 5, 0), s.att(k).R);
    const Status st = e.update(z.n, z.r);
    if (i < s.cfg.maxConsecutiveOutliers)
      EXPECT_EQ(st, vpTargetMotionEstimator::UPDATE_REJECTED_OUTLIER) << i;
    else
      EXPECT_EQ(st, vpTargetMotionEstimator::UPDATE_REINITIALISED);
  }
  EXPECT_EQ(e.getOutlierCount(), 1u + s.cfg.maxConsecutiveOutliers);
  EXPECT_EQ(e.getUpdateCount(), updates + 1);
  EXPECT_LT((eig(e.getRelativePosition()) - (s.pRel(k) + Vec3(0, 5, 0))).norm(), 1e-9);
  // ... and follows the new position from there.
  ++k;
  s.propagate(e, k);
  const Measurement z = s.meas(k);
  const Measurement zj = exact(s.cfg, s.pRel(k) + Vec3(0, 5, 0), s.att(k).R);
  EXPECT_EQ(e.update(zj.n, zj.r), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  (void)z;

  // maxConsecutiveOutliers = 0: the first gated measurement restarts the track.
  Script s0;
  s0.cfg.maxConsecutiveOutliers = 0;
  vpTargetMotionEstimator e0(s0.cfg);
  for (k = 0; k < 20; ++k) {
    s0.propagate(e0, k);
    const Measurement m = s0.meas(k);
    e0.update(m.n, m.r);
  }
  s0.propagate(e0, k);
  const Measurement j0 = exact(s0.cfg, s0.pRel(k) + Vec3(0, 5, 0), s0.att(k).R);
  EXPECT_EQ(e0.update(j0.n, j0.r), vpTargetMotionEstimator::UPDATE_REINITIALISED);
  EXPECT_EQ(e0.getOutlierCount(), 0u);
}

TEST(TargetMotionEstimator, InitialisationAndReset)
{
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  EXPECT_FALSE(e.isInitialised());
  EXPECT_FALSE(e.isTrustworthy());
  EXPECT_TRUE(std::isinf(e.getPositionStd()));
  EXPECT_TRUE(std::isinf(e.getVelocityStd()));
  EXPECT_EQ(stateOf(e), Vec9::Zero());
  EXPECT_EQ(e.getLastNIS(), 0.0);
  EXPECT_EQ(e.predictTargetMotion(5, 0.05).getRows(), 6u);
  const Measurement z = s.meas(0);
  EXPECT_THROW(e.update(z.n, z.r), vpException); // no attitude recorded yet
  s.propagate(e, 0);
  s.propagate(e, 1);
  EXPECT_FALSE(e.isInitialised());
  EXPECT_EQ(e.getStepsSinceUpdate(), 1u);
  const Measurement z1 = s.meas(1);
  EXPECT_EQ(e.update(z1.n, z1.r), vpTargetMotionEstimator::UPDATE_INITIALISED);
  EXPECT_TRUE(e.isInitialised());
  EXPECT_EQ(e.getUpdateCount(), 1u);
  EXPECT_EQ(e.getStepsSinceUpdate(), 0u);
  EXPECT_EQ(e.getLastNIS(), 0.0);
  // p = R_WB (R_BC n r + p_BC), v_T = a_T = 0; covariance blocks R, sigma_v^2 I, sigma_a^2 I.
  const vpRotationMatrix R_WB = s.att(1).R;
  const Vec3 zW = eig(R_WB) * (eig(s.cfg.R_BC) * eig(z1.n) * z1.r + eig(s.cfg.p_BC));
  const Mat3 RWC = eig(R_WB) * eig(s.cfg.R_BC);
  const Mat3 Rw = RWC * convertedCovariance(s.cfg, eig(z1.n), z1.r) * RWC.transpose();
  const Vec9 x = stateOf(e);
  const Mat9 P = eig9(e.getCovariance());
  EXPECT_LT((x.head<3>() - zW).norm(), 1e-12);
  EXPECT_EQ(x.tail<6>(), (Eigen::Matrix<double, 6, 1>::Zero()));
  EXPECT_LT((P.block<3, 3>(0, 0) - Rw).cwiseAbs().maxCoeff(), 1e-9 * Rw.norm());
  EXPECT_LT((P.block<3, 3>(3, 3) - 9.0 * Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((P.block<3, 3>(6, 6) - 9.0 * Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(e.getVelocityStd(), 3.0, 1e-9); // initialVelocityStd
  const double cross = P.block<3, 6>(0, 3).cwiseAbs().maxCoeff();
  EXPECT_EQ(cross, 0.0);
  EXPECT_NEAR(e.getPositionStd(), std::sqrt(Eigen::SelfAdjointEigenSolver<Mat3>(Rw).eigenvalues()[2]), 1e-9);
  // A copy evolves like the original.
  vpTargetMotionEstimator copy(e);
  s.propagate(e, 2);
  s.propagate(copy, 2);
  expectSameEstimate(e, copy, 0.0);
  // reset: back to the constructed state, the configuration kept.
  e.reset();
  EXPECT_FALSE(e.isInitialised());
  EXPECT_EQ(e.getUpdateCount(), 0u);
  EXPECT_EQ(e.getOutlierCount(), 0u);
  EXPECT_EQ(e.getStepsSinceUpdate(), 0u);
  EXPECT_EQ(e.getLastNIS(), 0.0);
  EXPECT_THROW(e.update(z1.n, z1.r), vpException);
  EXPECT_EQ(e.getConfig().pixelNoise, s.cfg.pixelNoise);
  s.propagate(e, 3);
  EXPECT_EQ(e.update(z1.n, z1.r), vpTargetMotionEstimator::UPDATE_INITIALISED);
}

TEST(TargetMotionEstimator, PredictionMatchesTheSingerMeanIntegrated)
{
  for (double tau : {1.0, 0.02, 50.0}) {
    Script s;
    s.cfg.tau = tau;
    vpTargetMotionEstimator e(s.cfg);
    warmUp(e);
    const Vec3 v0 = eig(e.getTargetVelocity()), a0 = eig(e.getTargetAcceleration());
    ASSERT_GT(v0.norm(), 0.1);
    for (double dt : {0.05, 0.13}) {
      const unsigned int N = 30;
      const vpMatrix pred = e.predictTargetMotion(N, dt);
      ASSERT_EQ(pred.getRows(), N + 1);
      ASSERT_EQ(pred.getCols(), 6u);
      // RK4 of d' = v, v' = a, a' = -a / tau, 200 sub-steps per dt.
      Vec3 d = Vec3::Zero(), v = v0, a = a0;
      const int sub = 200;
      const double h = dt / sub;
      for (unsigned int k = 0; k <= N; ++k) {
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(pred[k][i], d[i], 1e-9 * (1.0 + std::fabs(d[i]))) << "tau " << tau << " k " << k;
          EXPECT_NEAR(pred[k][3 + i], v[i], 1e-9 * (1.0 + std::fabs(v[i]))) << "tau " << tau << " k " << k;
        }
        for (int j = 0; j < sub; ++j) {
          auto f = [tau](const Eigen::Matrix<double, 9, 1> &y) {
            Eigen::Matrix<double, 9, 1> dy;
            dy << y.segment<3>(3), y.segment<3>(6), -y.segment<3>(6) / tau;
            return dy;
          };
          Eigen::Matrix<double, 9, 1> y;
          y << d, v, a;
          const auto k1 = f(y), k2 = f(y + h / 2 * k1), k3 = f(y + h / 2 * k2), k4 = f(y + h * k3);
          y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
          d = y.head<3>();
          v = y.segment<3>(3);
          a = y.tail<3>();
        }
      }
    }
    EXPECT_THROW(e.predictTargetMotion(10, 0.0), vpException);
    EXPECT_THROW(e.predictTargetMotion(10, std::nan("")), vpException);
    EXPECT_THROW(e.predictTargetMotion(200000, 0.05), vpException);
  }
}

TEST(TargetMotionEstimator, BadInputThrowsAndLeavesTheEstimatorUnchanged)
{
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  warmUp(e);
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const vpQuaternionVector qOk = attitude(0.1, 0.0, 0.0).q;
  const vpColVector vOk = col(Vec3(1, 0, 0)), nOk = col(Vec3(0.1, 0.0, 1.0).normalized());
  const std::vector<std::function<void()>> bad = {
      [&] { e.propagate(vpColVector(2, 0.0), qOk); },
      [&] { e.propagate(col(Vec3(nan, 0, 0)), qOk); },
      [&] { e.propagate(col(Vec3(0, inf, 0)), qOk); },
      [&] { e.propagate(vOk, vpQuaternionVector(0, 0, 0, 1.01)); },
      [&] { e.propagate(vOk, vpQuaternionVector(0, 0, 0, 0)); },
      [&] { e.propagate(vOk, vpQuaternionVector(nan, 0, 0, 1)); },
      [&] { e.update(vpColVector(2, 0.0), 5.0); },
      [&] { e.update(col(Vec3(nan, 0, 1)), 5.0); },
      [&] { e.update(col(Vec3(0, 0, 0)), 5.0); },
      [&] { e.update(col(Vec3(0, 0, -1)), 5.0); },
      [&] { e.update(col(Vec3(1, 0, 0)), 5.0); },
      [&] { e.update(nOk, 0.0); },
      [&] { e.update(nOk, -1.0); },
      [&] { e.update(nOk, nan); },
      [&] { e.update(nOk, inf); },
      [&] { e.update(nOk, 2e6); },
      [&] {
        vpTargetMotionEstimatorConfig c = s.cfg;
        c.dt = -1;
        e.setConfig(c);
      },
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const Snapshot before(e);
    EXPECT_THROW(bad[i](), vpException) << "case " << i;
    EXPECT_TRUE(Snapshot(e) == before) << "case " << i;
  }
  EXPECT_EQ(e.getConfig().dt, s.cfg.dt);
  // A quaternion within 1e-3 of unit norm is accepted (and normalised).
  EXPECT_NO_THROW(e.propagate(vOk, vpQuaternionVector(0, 0, 0, 1.0009)));

  // Every configuration field is checked, and the message names it.
  const std::vector<std::pair<const char *, std::function<void(vpTargetMotionEstimatorConfig &)>>> fields = {
      {"dt", [](vpTargetMotionEstimatorConfig &c) { c.dt = 0; }},
      {"dt", [&](vpTargetMotionEstimatorConfig &c) { c.dt = nan; }},
      {"tau", [](vpTargetMotionEstimatorConfig &c) { c.tau = -1; }},
      {"sigmaAcceleration", [](vpTargetMotionEstimatorConfig &c) { c.sigmaAcceleration = -1; }},
      {"sigmaAccelerationQuiet", [](vpTargetMotionEstimatorConfig &c) { c.sigmaAccelerationQuiet = -0.1; }},
      {"sigmaAccelerationQuiet", [&](vpTargetMotionEstimatorConfig &c) { c.sigmaAccelerationQuiet = inf; }},
      {"modeSwitchRate", [](vpTargetMotionEstimatorConfig &c) { c.modeSwitchRate = -1; }},
      {"frequencyTimeConstant", [](vpTargetMotionEstimatorConfig &c) { c.frequencyTimeConstant = 0; }},
      {"minManoeuvreFrequency", [](vpTargetMotionEstimatorConfig &c) { c.minManoeuvreFrequency = 0; }},
      {"maxManoeuvreFrequency", [](vpTargetMotionEstimatorConfig &c) { c.maxManoeuvreFrequency = 0.2; }},
      {"manoeuvreFrequencies",
       [](vpTargetMotionEstimatorConfig &c) {
         c.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
         c.adaptiveFrequency = true;
         c.manoeuvreFrequencies = {0.0, 1.0};
       }},
      {"sigmaDriftRest", [](vpTargetMotionEstimatorConfig &c) { c.sigmaDriftRest = -0.01; }},
      {"sigmaDriftRest", [&](vpTargetMotionEstimatorConfig &c) { c.sigmaDriftRest = nan; }},
      {"restEntryRate", [](vpTargetMotionEstimatorConfig &c) { c.restEntryRate = -1e-4; }},
      {"restEntryRate", [&](vpTargetMotionEstimatorConfig &c) { c.restEntryRate = inf; }},
      {"modeSwitchRate", [&](vpTargetMotionEstimatorConfig &c) { c.modeSwitchRate = nan; }},
      {"pixelNoise", [](vpTargetMotionEstimatorConfig &c) { c.pixelNoise = 0; }},
      {"rangeNoise", [](vpTargetMotionEstimatorConfig &c) { c.rangeNoise = 0; }},
      {"velocityNoise", [&](vpTargetMotionEstimatorConfig &c) { c.velocityNoise = inf; }},
      {"cam", [](vpTargetMotionEstimatorConfig &c) { c.cam.initPersProjWithoutDistortion(-400, 400, 300, 200); }},
      {"p_BC", [](vpTargetMotionEstimatorConfig &c) { c.p_BC = vpColVector(2, 0.0); }},
      {"p_BC", [&](vpTargetMotionEstimatorConfig &c) { c.p_BC[1] = nan; }},
      {"R_BC", [](vpTargetMotionEstimatorConfig &c) { c.R_BC[0][0] = 2; }},
      {"R_BC",
       [](vpTargetMotionEstimatorConfig &c) {
         for (unsigned int j = 0; j < 3; ++j)
           c.R_BC[0][j] = -c.R_BC[0][j]; // a reflection
       }},
      {"initialVelocityStd", [](vpTargetMotionEstimatorConfig &c) { c.initialVelocityStd = -1; }},
      {"initialAccelerationStd", [&](vpTargetMotionEstimatorConfig &c) { c.initialAccelerationStd = nan; }},
      {"maxLatencySteps", [](vpTargetMotionEstimatorConfig &c) { c.maxLatencySteps = 20000; }},
      {"gateThreshold", [](vpTargetMotionEstimatorConfig &c) { c.gateThreshold = 0; }},
      {"maxPositionStd", [&](vpTargetMotionEstimatorConfig &c) { c.maxPositionStd = nan; }},
      {"maxRelativePositionStd", [&](vpTargetMotionEstimatorConfig &c) { c.maxRelativePositionStd = -0.1; }},
  };
  for (const auto &f : fields) {
    vpTargetMotionEstimatorConfig c;
    EXPECT_NO_THROW(c.validate());
    f.second(c);
    try {
      c.validate();
      ADD_FAILURE() << f.first << " not rejected";
    } catch (const vpException &ex) {
      EXPECT_EQ(ex.getCode(), vpException::badValue);
      EXPECT_NE(std::string(ex.what()).find(f.first), std::string::npos) << ex.what();
    }
    EXPECT_THROW(vpTargetMotionEstimator bad(c), vpException) << f.first;
  }
}

TEST(TargetMotionEstimator, TooOldAndOutOfOrderMeasurementsAreDropped)
{
  Script s;
  s.cfg.maxLatencySteps = 3;
  vpTargetMotionEstimator e(s.cfg);
  s.propagate(e, 0);
  s.propagate(e, 1);
  const Measurement z = s.meas(0);
  Snapshot before(e);
  EXPECT_EQ(e.update(z.n, z.r, 2), vpTargetMotionEstimator::UPDATE_TOO_OLD); // only 2 steps recorded
  EXPECT_TRUE(Snapshot(e) == before);
  for (int k = 2; k < 12; ++k) {
    s.propagate(e, k);
    const Measurement m = s.meas(k);
    e.update(m.n, m.r);
  }
  s.propagate(e, 12);
  before = Snapshot(e);
  EXPECT_EQ(e.update(z.n, z.r, 4), vpTargetMotionEstimator::UPDATE_TOO_OLD); // older than maxLatencySteps
  EXPECT_TRUE(Snapshot(e) == before);
  // Step 11 was fused; a measurement of step 10 now is out of order; two of the same step are both fused.
  EXPECT_EQ(e.update(s.meas(10).n, s.meas(10).r, 2), vpTargetMotionEstimator::UPDATE_TOO_OLD);
  EXPECT_TRUE(Snapshot(e) == before);
  const Measurement m11 = s.meas(11);
  EXPECT_EQ(e.update(m11.n, m11.r, 1), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  EXPECT_EQ(e.update(m11.n, m11.r, 1), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  const Measurement m12 = s.meas(12);
  EXPECT_EQ(e.update(m12.n, m12.r, 0), vpTargetMotionEstimator::UPDATE_ACCEPTED);
  EXPECT_EQ(e.getStepsSinceUpdate(), 0u);
}

TEST(TargetMotionEstimator, PropagateAndUpdateDoNotAllocate)
{
#ifndef VP_TEST_COUNT_ALLOCATIONS
  GTEST_SKIP() << "allocation counting needs glibc without AddressSanitizer";
#endif
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  warmUp(e);
  std::vector<vpColVector> v, n;
  std::vector<vpQuaternionVector> q;
  std::vector<double> r;
  for (int k = 0; k < 100; ++k) {
    v.push_back(col(s.v(k)));
    q.push_back(s.att(k).q);
    const Measurement z = s.meas(k);
    n.push_back(z.n);
    r.push_back(z.r);
  }
  g_allocations = 0;
  g_countAllocations = true;
  for (int k = 0; k < 100; ++k) {
    e.propagate(v[k], q[k]);
    e.update(n[k], r[k], k % 4 == 0 ? 3u : 0u);
  }
  g_countAllocations = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // The counter is live: a getter that returns a vpColVector allocates.
  g_countAllocations = true;
  const vpColVector p = e.getRelativePosition();
  g_countAllocations = false;
  EXPECT_GT(g_allocations.load(), 0);
  EXPECT_EQ(p.size(), 3u);
}

TEST(TargetMotionEstimator, AdaptiveBankAndRestModelDoNotAllocate)
{
#ifndef VP_TEST_COUNT_ALLOCATIONS
  GTEST_SKIP() << "allocation counting needs glibc without AddressSanitizer";
#endif
  // The flight adapter's models (quiet, one harmonic model following the frequency, rest) on a fast gate seen from a
  // fixed vehicle: the bank is re-centred (its matrices recomputed) inside the counted steps.
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  cfg.manoeuvreFrequencies = {1.0};
  cfg.adaptiveFrequency = true;
  cfg.restModel = true;
  const vpSimulatedTarget gate = vpSimulatedTarget::gate(vpColVector({4, 0, 1}), 1.0, 2.2, 0.0, 0.0);
  vpCameraSensorModel camera(cfg.cam, 752, 480, cfg.p_BC, 0.0);
  camera.setPixelNoise(0.5);
  camera.setRangeNoise(0.01);
  const Attitude att = attitude(0.0, 0.0, 0.0);
  const vpHomogeneousMatrix wMb(vpTranslationVector(0, 0, 1), att.R);
  std::vector<vpCameraMeasurement> z;
  for (int k = 0; k < 300; ++k)
    z.push_back(camera.measure(wMb, gate.position(k * cfg.dt)));
  const vpColVector v0(3, 0.0);
  vpTargetMotionEstimator e(cfg);
  for (int k = 0; k < 100; ++k) {
    e.propagate(v0, att.q);
    if (z[k].valid)
      e.update(z[k].bearing, z[k].range);
  }
  const double before = e.getManoeuvreFrequency();
  g_allocations = 0;
  g_countAllocations = true;
  for (int k = 100; k < 300; ++k) {
    e.propagate(v0, att.q);
    if (z[k].valid)
      e.update(z[k].bearing, z[k].range);
  }
  g_countAllocations = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_NE(e.getManoeuvreFrequency(), before);
  // reset() puts the bank back where it was configured; a configuration without harmonic models has none.
  e.reset();
  EXPECT_DOUBLE_EQ(e.getManoeuvreFrequency(), 1.0);
  cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_JERK;
  e.setConfig(cfg);
  EXPECT_EQ(e.getManoeuvreFrequency(), 0.0);
}

// ---------------------------------------------------------------------------------------------------------------
// Interacting Multiple Model: quiet (sigma_a = sigmaAccelerationQuiet) + manoeuvring (sigmaAcceleration) Singer models.

namespace {
//! The three filters compared: the single Singer filter with sigma_a = 0.3 and with 6 m/s^2, and the IMM of both.
struct Filters
{
  vpTargetMotionEstimatorConfig quiet, manoeuvring, imm;
  Filters(double pixelNoise, double rangeNoise)
  {
    imm = singerImmConfig();
    imm.pixelNoise = pixelNoise;
    imm.rangeNoise = rangeNoise;
    quiet = manoeuvring = imm;
    quiet.interactingModels = manoeuvring.interactingModels = false;
    quiet.sigmaAcceleration = imm.sigmaAccelerationQuiet;
  }
};

struct RestResult
{
  double rmsPosition = 0.0, rmsVelocity = 0.0, rmsAcceleration = 0.0, meanManoeuvre = 0.0, fractionManoeuvre = 0.0;
};

/*!
  Target at rest, vehicle approaching it from 20 m to 2 m in \p duration (r(t) = 11 + 9 cos(pi t / T), along x, with
  a small lateral and vertical offset), yawing towards it with +-0.1 rad of pitch and roll; its position integrates
  its velocity with the trapezoid (the filter's input model). Measurements as vpCameraSensorModel with the given noise
  every step. Errors of the target velocity and acceleration (truth 0) after the first second, over \p M runs.
*/
RestResult restApproach(const vpTargetMotionEstimatorConfig &cfg, double sigmaPx, double sigmaR, int M, double duration,
                        unsigned int seed)
{
  RestResult res;
  std::mt19937_64 rng(seed);
  const int K = static_cast<int>(std::lround(duration / cfg.dt));
  const Vec3 pT(0.0, 0.0, 1.0);
  auto pVof = [duration](double t) {
    return Vec3(-(11.0 + 9.0 * std::cos(M_PI * t / duration)), 0.5 * std::sin(0.3 * t), 0.8);
  };
  auto vVof = [duration](double t) {
    return Vec3(9.0 * M_PI / duration * std::sin(M_PI * t / duration), 0.15 * std::cos(0.3 * t), 0.0);
  };
  double sp = 0, sv = 0, sa = 0, mu = 0, above = 0;
  int n = 0;
  for (int m = 0; m < M; ++m) {
    vpTargetMotionEstimator est(cfg);
    Vec3 pV = pVof(0.0);
    for (int k = 0; k < K; ++k) {
      const double t = k * cfg.dt;
      if (k > 0)
        pV += 0.5 * cfg.dt * (vVof(t - cfg.dt) + vVof(t));
      const Vec3 pRel = pT - pV;
      const Attitude att = attitude(std::atan2(pRel[1], pRel[0]), 0.1 * std::sin(1.1 * t + m), 0.1 * std::sin(0.7 * t));
      est.propagate(col(vVof(t)), att.q);
      const Measurement z = measure(cfg, pRel, att.R, sigmaPx, sigmaR, rng);
      if (z.valid)
        est.update(z.n, z.r);
      if (t >= 1.0) {
        sp += (eig(est.getRelativePosition()) - pRel).squaredNorm();
        sv += eig(est.getTargetVelocity()).squaredNorm();
        sa += eig(est.getTargetAcceleration()).squaredNorm();
        mu += est.getManoeuvreProbability();
        above += est.getManoeuvreProbability() > 0.5;
        ++n;
      }
    }
  }
  res.rmsPosition = std::sqrt(sp / n);
  res.rmsVelocity = std::sqrt(sv / n);
  res.rmsAcceleration = std::sqrt(sa / n);
  res.meanManoeuvre = mu / n;
  res.fractionManoeuvre = above / n;
  return res;
}
} // namespace

TEST(TargetMotionEstimator, ImmKeepsATargetAtRestQuietUnderHeavyNoise)
{
  // Worst noise: 1.7 px, 8.8 % of the range, the vehicle approaching from 20 m to 2 m over 15 s; 8 runs.
  const Filters f(1.7, 0.088);
  const RestResult q = restApproach(f.quiet, 1.7, 0.088, 8, 15.0, 31u);
  const RestResult m = restApproach(f.manoeuvring, 1.7, 0.088, 8, 15.0, 31u);
  const RestResult i = restApproach(f.imm, 1.7, 0.088, 8, 15.0, 31u);
  std::printf("[IMM at rest, 1.7 px / 8.8 %%, 20 -> 2 m] RMS position / velocity / acceleration: single 0.3 %.3f m "
              "%.3f m/s %.3f m/s^2 | single 6 %.3f m %.3f m/s %.3f m/s^2 | IMM %.3f m %.3f m/s %.3f m/s^2; manoeuvre "
              "probability mean %.3f, > 0.5 at %.1f %% of the steps\n",
              q.rmsPosition, q.rmsVelocity, q.rmsAcceleration, m.rmsPosition, m.rmsVelocity, m.rmsAcceleration,
              i.rmsPosition, i.rmsVelocity, i.rmsAcceleration, i.meanManoeuvre, 100.0 * i.fractionManoeuvre);
  EXPECT_LT(i.rmsVelocity, 0.5 * m.rmsVelocity);
  EXPECT_LT(i.rmsAcceleration, 0.5 * m.rmsAcceleration);
  EXPECT_LT(i.rmsPosition, m.rmsPosition);
  EXPECT_LT(i.meanManoeuvre, 0.2);
  EXPECT_LT(i.fractionManoeuvre, 0.1);
}

TEST(TargetMotionEstimator, ImmFollowsTheManoeuvresLikeTheManoeuvringModel)
{
  // Vehicle following 3 m behind (as AccuracyOnTheScenarioTargets), 20 s, errors after the first second. S path:
  // lateral acceleration up to 7.4 m/s^2; gate: 1 m amplitude, 2 m/s peak speed, reversing at 4 m/s^2.
  vpColVector p0(3, 0.0);
  p0[2] = 1.0;
  const struct
  {
    const char *name;
    vpSimulatedTarget target;
  } targets[] = {{"sPath", vpSimulatedTarget::sPath(p0, 3.6, 3.0, 4.0, 1.0)},
                 {"gate", vpSimulatedTarget::gate(p0, 1.0, 2.0)}};
  const struct
  {
    const char *name;
    double camPx, camR, filterPx, filterR;
  } noises[] = {{"noise-free (filter floors 0.5 px / 0.5 %)", 0.0, 0.0, 0.5, 0.005},
                {"1 px / 3 %", 1.0, 0.03, 1.0, 0.03}};
  for (const auto &nz : noises) {
    const Filters f(nz.filterPx, nz.filterR);
    for (const auto &tg : targets) {
      const FlightResult q = fly(f.quiet, tg.target, 20.0, 0, false, 41u, nz.camPx, nz.camR);
      const FlightResult m = fly(f.manoeuvring, tg.target, 20.0, 0, false, 41u, nz.camPx, nz.camR);
      const FlightResult i = fly(f.imm, tg.target, 20.0, 0, false, 41u, nz.camPx, nz.camR);
      std::printf("[IMM %s, %s] RMS position / velocity: single 0.3 %.3f m %.3f m/s (gated %d) | single 6 %.3f m "
                  "%.3f m/s (gated %d) | IMM %.3f m %.3f m/s (gated %d); manoeuvre probability %.2f where |a_T| > 2 "
                  "m/s^2, %.2f where < 0.5\n",
                  tg.name, nz.name, q.rmsPosition, q.rmsVelocity, q.rejected, m.rmsPosition, m.rmsVelocity, m.rejected,
                  i.rmsPosition, i.rmsVelocity, i.rejected, i.muManoeuvring, i.muQuiet);
      // Measured (see doc/target_estimation.md): with 1 px / 3 % the IMM is within 1.45x of the single sigma_a = 6
      // filter (better on the S path); noise-free, its velocity error is 1.7x (S path) to 4.3x (gate) that of the
      // sigma_a = 6 filter, whose errors there are tiny, because measurements better than the assumed floors cannot
      // tell the quiet model wrong. Always better than the single sigma_a = 0.3 filter.
      EXPECT_LT(i.rmsVelocity, q.rmsVelocity) << tg.name << " " << nz.name;
      EXPECT_LT(i.rmsPosition, q.rmsPosition) << tg.name << " " << nz.name;
      if (nz.camPx > 0.0) {
        EXPECT_LT(i.rmsPosition, 1.5 * m.rmsPosition) << tg.name << " " << nz.name;
        EXPECT_LT(i.rmsVelocity, 1.45 * m.rmsVelocity) << tg.name << " " << nz.name;
        EXPECT_LT(i.rmsVelocity, 0.6 * q.rmsVelocity) << tg.name << " " << nz.name;
      }
      EXPECT_GT(i.muManoeuvring, 0.2) << tg.name << " " << nz.name;
    }
  }
}

TEST(TargetMotionEstimator, ImmIsApproximatelyConsistentOnASwitchingTruth)
{
  // The truth switches between the two Singer models as the assumed Markov chain (0.5/s, sigma_a 0.3 and 6 m/s^2),
  // the range sweeping 2 -> 20 -> 2 m as in ConsistentOnTheMatchedModel; worst noise.
  const int M = 100, K = 200;
  vpTargetMotionEstimatorConfig cfg = singerImmConfig();
  cfg.pixelNoise = 1.7;
  cfg.rangeNoise = 0.088;
  const ConsistencyResult r = runConsistency(cfg, M, K, 1.7, 0.088, 17u, true);
  std::printf("[IMM consistency, switching truth, 1.7 px / 8.8 %%, M %d, K %d] NEES (9 dof): mean %.2f (exact-filter "
              "95%% band [%.2f, %.2f], inside at %.1f %% of the steps) | NIS (3 dof): mean %.2f, inside [%.2f, %.2f] "
              "at %.1f %% | truth manoeuvring %.1f %% of the time; manoeuvre probability %.2f in the quiet mode, %.2f "
              "in the manoeuvring one | gated %d, re-initialised %d\n",
              M, K, r.neesMean, r.neesLo, r.neesHi, 100.0 * r.neesFractionInside, r.nisMean, r.nisLo, r.nisHi,
              100.0 * r.nisFractionInside, 100.0 * r.modeFraction, r.manoeuvreProbability[0], r.manoeuvreProbability[1],
              r.rejected, r.reinitialised);
  EXPECT_GT(r.neesMean, 0.85 * 9.0);
  EXPECT_LT(r.neesMean, 1.2 * 9.0);
  EXPECT_GT(r.nisMean, 0.85 * 3.0);
  EXPECT_LT(r.nisMean, 1.2 * 3.0);
  EXPECT_LT(r.manoeuvreProbability[0], r.manoeuvreProbability[1]);
}

//! Feeds \p a and \p b the same 60 steps of \p s (every third measurement 2 steps late) and checks that they agree on
//! every update's status and NIS.
void replayBoth(Script &s, vpTargetMotionEstimator &a, vpTargetMotionEstimator &b)
{
  for (int k = 0; k < 60; ++k) {
    s.propagate(a, k);
    s.propagate(b, k);
    const Measurement z = s.meas(k);
    EXPECT_EQ(a.update(z.n, z.r, k % 3 == 0 && k > 3 ? 2u : 0u), b.update(z.n, z.r, k % 3 == 0 && k > 3 ? 2u : 0u));
    EXPECT_NEAR(a.getLastNIS(), b.getLastNIS(), 1e-9 * (1.0 + b.getLastNIS()));
  }
}

TEST(TargetMotionEstimator, ImmOfTwoEqualModelsIsTheSingleFilter)
{
  // With sigmaAccelerationQuiet = sigmaAcceleration, mixing, per-model update and combination must give back the
  // single Singer filter (and probabilities that stay at the prior).
  Script s;
  s.cfg.sigmaAccelerationQuiet = s.cfg.sigmaAcceleration;
  vpTargetMotionEstimatorConfig single = s.cfg;
  single.interactingModels = false;
  vpTargetMotionEstimator a(s.cfg), b(single);
  replayBoth(s, a, b);
  expectSameEstimate(a, b, 1e-9, false);
  EXPECT_NEAR(a.getManoeuvreProbability(), 0.5, 1e-12);
  EXPECT_EQ(b.getManoeuvreProbability(), 1.0);
}

TEST(TargetMotionEstimator, BankOfEqualHarmonicModelsIsOneHarmonicModel)
{
  // Without mode switching, an IMM of the quiet model and two equal harmonic models must give back the IMM of the
  // quiet model and one of them (the two copies share its prior probability and evolve alike): checks the update,
  // likelihood normalisation, combination and prediction over more than two models.
  Script s;
  s.cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  s.cfg.modeSwitchRate = 0.0;
  vpTargetMotionEstimatorConfig two = s.cfg, three = s.cfg;
  two.manoeuvreFrequencies = {1.4};
  three.manoeuvreFrequencies = {1.4, 1.4};
  vpTargetMotionEstimator a(three), b(two);
  replayBoth(s, a, b);
  expectSameEstimate(a, b, 1e-9, false);
  EXPECT_NEAR(a.getManoeuvreProbability(), b.getManoeuvreProbability(), 1e-9);
  const vpMatrix Da = a.predictTargetMotion(20, 0.05), Db = b.predictTargetMotion(20, 0.05);
  for (unsigned int k = 0; k <= 20; ++k)
    for (unsigned int i = 0; i < 6; ++i)
      EXPECT_NEAR(Da[k][i], Db[k][i], 1e-9) << k << " " << i;
}

TEST(TargetMotionEstimator, ImmModeProbabilitiesAtInitialisationAndRestart)
{
  Script s;
  vpTargetMotionEstimator e(s.cfg);
  EXPECT_EQ(e.getManoeuvreProbability(), 0.0);
  s.propagate(e, 0);
  const Measurement z = s.meas(0);
  ASSERT_EQ(e.update(z.n, z.r), vpTargetMotionEstimator::UPDATE_INITIALISED);
  EXPECT_EQ(e.getManoeuvreProbability(), 0.5);
  int k = 1;
  for (; k < 40; ++k) {
    s.propagate(e, k);
    const Measurement m = s.meas(k);
    e.update(m.n, m.r);
    EXPECT_GE(e.getManoeuvreProbability(), 0.0);
    EXPECT_LE(e.getManoeuvreProbability(), 1.0);
  }
  EXPECT_NE(e.getManoeuvreProbability(), 0.5);
  // A persistent 5 m jump: rejected maxConsecutiveOutliers times, then the track restarts at the prior 0.5 / 0.5.
  for (unsigned int i = 0; i <= s.cfg.maxConsecutiveOutliers; ++i, ++k) {
    s.propagate(e, k);
    const Measurement j = exact(s.cfg, s.pRel(k) + Vec3(0, 5, 0), s.att(k).R);
    const Status st = e.update(j.n, j.r);
    EXPECT_EQ(st, i < s.cfg.maxConsecutiveOutliers ? vpTargetMotionEstimator::UPDATE_REJECTED_OUTLIER
                                                   : vpTargetMotionEstimator::UPDATE_REINITIALISED);
  }
  EXPECT_EQ(e.getManoeuvreProbability(), 0.5);
  e.reset();
  EXPECT_EQ(e.getManoeuvreProbability(), 0.0);
}

namespace {
/*!
  Mean and RMS of the estimated minus the true range over \p M runs of \p K steps (after the first 2 s): a target
  \p r0 ahead on the optical axis, the vehicle level and both moving with \p speed along x (the relative position
  constant), bearing and range measured every step as vpCameraSensorModel.
*/
std::pair<double, double> rangeBias(const vpTargetMotionEstimatorConfig &cfg, double r0, double speed, double sigmaR,
                                    int M, int K, unsigned int seed)
{
  std::mt19937_64 rng(seed);
  const Attitude att = attitude(0.0, 0.0, 0.0);
  const Vec3 pRel = eig(att.R) * (eig(cfg.R_BC) * Vec3(0, 0, r0) + eig(cfg.p_BC));
  double s = 0, s2 = 0;
  int n = 0;
  for (int m = 0; m < M; ++m) {
    vpTargetMotionEstimator est(cfg);
    for (int k = 0; k < K; ++k) {
      est.propagate(col(Vec3(speed, 0, 0)), att.q);
      const Measurement z = measure(cfg, pRel, att.R, 0.5, sigmaR, rng);
      est.update(z.n, z.r);
      if (k * cfg.dt >= 2.0) {
        const Vec3 pC = eig(cfg.R_BC).transpose() * (eig(est.getRelativePosition()) - eig(cfg.p_BC));
        const double e = pC.norm() - r0;
        s += e;
        s2 += e * e;
        ++n;
      }
    }
  }
  return {s / n, std::sqrt(s2 / n)};
}
} // namespace

TEST(TargetMotionEstimator, RangeEstimateIsUnbiasedUnderLargeRangeNoise)
{
  // 10 % range noise (the Monte-Carlo's worst), 3 m, target and vehicle at rest or both moving at 3.6 m/s.
  for (auto model : {vpTargetMotionEstimatorConfig::MOTION_SINGER_ACCELERATION,
                     vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_JERK}) {
    for (double speed : {0.0, 3.6}) {
      vpTargetMotionEstimatorConfig cfg = singerImmConfig();
      cfg.motionModel = model;
      cfg.sigmaAccelerationQuiet = 2.0;
      cfg.pixelNoise = 0.5;
      cfg.rangeNoise = 0.1;
      const std::pair<double, double> b = rangeBias(cfg, 3.0, speed, 0.1, 20, 200, 5u);
      std::printf("[range bias, 10 %% noise, r = 3 m, model %d, speed %.1f] mean %+.3f m, RMS %.3f m\n",
                  static_cast<int>(model), speed, b.first, b.second);
      EXPECT_LT(std::abs(b.first), 0.05);
    }
  }
}

namespace {
//! The flight adapter's motion models (quiet acceleration model of 2 m/s^2 and the harmonic bank), with or without
//! the rest model.
vpTargetMotionEstimatorConfig flightModels(double pixelNoise, double rangeNoise, bool rest)
{
  vpTargetMotionEstimatorConfig c = singerImmConfig();
  c.pixelNoise = pixelNoise;
  c.rangeNoise = rangeNoise;
  c.motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  c.sigmaAccelerationQuiet = 2.0;
  c.restModel = rest;
  c.restEntryRate = 1e-4;
  return c;
}

/*!
  A target that moves, stops and moves again along y at 2 m/s: rest at t = 0, a 1 s half-cosine ramp up, cruise, a
  1 s ramp down ending at \p tStop, at rest until \p tGo, ramp up again and cruise to the end.
*/
struct StopAndGoTarget
{
  double tStop = 6.0, tGo = 14.0, speed = 2.0;
  // Distance covered by a half-cosine ramp from 0 to 1 over 1 s, after tau in [0, 1] of it (times the speed).
  static double rampUp(double tau) { return 0.5 * (tau - std::sin(M_PI * tau) / M_PI); }
  double distance(double t) const
  {
    const double stopStart = tStop - 1.0;
    double d = 0.0;
    d += rampUp(std::min(std::max(t, 0.0), 1.0));
    d += std::max(0.0, std::min(t, stopStart) - 1.0);
    if (t > stopStart) {
      const double tau = std::min(t - stopStart, 1.0);
      d += tau - rampUp(tau);
    }
    if (t > tGo) {
      d += rampUp(std::min(t - tGo, 1.0));
      d += std::max(0.0, t - tGo - 1.0);
    }
    return speed * d;
  }
  double velocity(double t) const
  {
    auto ramp = [](double tau) { return 0.5 * (1.0 - std::cos(M_PI * std::min(std::max(tau, 0.0), 1.0))); };
    if (t < tStop - 1.0)
      return speed * ramp(t);
    if (t < tGo)
      return speed * (1.0 - ramp(t - (tStop - 1.0)));
    return speed * ramp(t - tGo);
  }
};

struct StopAndGoResult
{
  double restWhileMoving = 0.0; //!< mean rest probability over the cruise before the stop
  double secondsToRest = 0.0;   //!< from tStop until the rest probability first exceeds 0.5
  double rmsAtRest = 0.0;       //!< position RMS from tStop + 2 s to tGo
  double secondsToMove = 0.0;   //!< from tGo until the rest probability first drops below 0.5
  double rmsAfterStart = 0.0;   //!< position RMS over the 3 s after tGo
};

/*!
  The vehicle hovers 3 m from the target's line (x) at its height, yawing towards it; measurements every step from
  vpCameraSensorModel (752 x 480); \p M runs, the results averaged.
*/
StopAndGoResult stopAndGo(const vpTargetMotionEstimatorConfig &cfg, double sigmaPx, double sigmaR, int M)
{
  const StopAndGoTarget target;
  StopAndGoResult res;
  const int K = static_cast<int>(std::lround(20.0 / cfg.dt));
  for (int m = 0; m < M; ++m) {
    vpCameraSensorModel camera(cfg.cam, 752, 480, cfg.p_BC, 0.0);
    camera.setPixelNoise(sigmaPx);
    camera.setRangeNoise(sigmaR);
    camera.setSeed(100u + static_cast<unsigned int>(m));
    vpTargetMotionEstimator est(cfg);
    const Vec3 pV(-3.0, 0.0, 1.0);
    double sMoving = 0, sRest = 0, sStart = 0, toRest = -1, toMove = -1;
    int nMoving = 0, nRest = 0, nStart = 0;
    for (int k = 0; k < K; ++k) {
      const double t = k * cfg.dt;
      const Vec3 pT(0.0, target.distance(t), 1.0);
      const Vec3 pRel = pT - pV;
      const Attitude att = attitude(std::atan2(pRel[1], pRel[0]), 0.0, 0.0);
      est.propagate(col(Vec3::Zero()), att.q);
      const vpHomogeneousMatrix wMb(vpTranslationVector(pV[0], pV[1], pV[2]), att.R);
      const vpCameraMeasurement z = camera.measure(wMb, col(pT));
      if (z.valid)
        est.update(z.bearing, z.range);
      const double rest = est.getRestProbability();
      const double e2 = (eig(est.getRelativePosition()) - pRel).squaredNorm();
      if (t >= 2.0 && t < target.tStop - 1.0) {
        sMoving += rest;
        ++nMoving;
      }
      if (t >= target.tStop && toRest < 0 && rest > 0.5)
        toRest = t - target.tStop;
      if (t >= target.tStop + 2.0 && t < target.tGo) {
        sRest += e2;
        ++nRest;
      }
      if (t >= target.tGo && toMove < 0 && rest < 0.5)
        toMove = t - target.tGo;
      if (t >= target.tGo && t < target.tGo + 3.0) {
        sStart += e2;
        ++nStart;
      }
    }
    res.restWhileMoving += sMoving / nMoving / M;
    res.secondsToRest += (toRest < 0 ? 1e3 : toRest) / M;
    res.rmsAtRest += std::sqrt(sRest / nRest) / M;
    res.secondsToMove += (toMove < 0 ? 1e3 : toMove) / M;
    res.rmsAfterStart += std::sqrt(sStart / nStart) / M;
  }
  return res;
}
} // namespace

TEST(TargetMotionEstimator, RestModelAveragesTheNoiseOfATargetAtRest)
{
  // Worst noise: 1.7 px, 8.8 % of the range, the vehicle approaching from 20 m to 2 m over 15 s; 8 runs.
  const RestResult without = restApproach(flightModels(1.7, 0.088, false), 1.7, 0.088, 8, 15.0, 31u);
  const RestResult with = restApproach(flightModels(1.7, 0.088, true), 1.7, 0.088, 8, 15.0, 31u);
  std::printf("[rest model, target at rest, 1.7 px / 8.8 %%, 20 -> 2 m] RMS position / velocity / acceleration: "
              "without %.3f m %.3f m/s %.3f m/s^2 | with %.3f m %.3f m/s %.3f m/s^2; manoeuvre probability %.3f -> "
              "%.3f\n",
              without.rmsPosition, without.rmsVelocity, without.rmsAcceleration, with.rmsPosition, with.rmsVelocity,
              with.rmsAcceleration, without.meanManoeuvre, with.meanManoeuvre);
  // Measured: 0.426 -> 0.166 m, 0.804 -> 0.180 m/s, manoeuvre probability 0.82 -> 0.11 (without it, the harmonic
  // models explain the range noise as a slow oscillation; the rest model starts at probability 0 and is earned).
  EXPECT_LT(with.rmsPosition, 0.5 * without.rmsPosition);
  EXPECT_LT(with.rmsVelocity, 0.35 * without.rmsVelocity);
  EXPECT_LT(with.meanManoeuvre, 0.3);
}

TEST(TargetMotionEstimator, RestModelSeesAStopAndLetsGoAtTheStart)
{
  for (const double sigmaR : {0.03, 0.088}) {
    const StopAndGoResult without = stopAndGo(flightModels(1.0, sigmaR, false), 1.0, sigmaR, 8);
    const StopAndGoResult with = stopAndGo(flightModels(1.0, sigmaR, true), 1.0, sigmaR, 8);
    std::printf("[rest model, stop and go at 2 m/s, 1 px / %.1f %%] rest probability while moving %.3f; seconds to "
                "rest %.2f, to move %.2f; RMS position at rest %.3f -> %.3f m, 3 s after the start %.3f -> %.3f m\n",
                100 * sigmaR, with.restWhileMoving, with.secondsToRest, with.secondsToMove, without.rmsAtRest,
                with.rmsAtRest, without.rmsAfterStart, with.rmsAfterStart);
    // Measured (3 % / 8.8 %): 0.74 / 0.81 s to rest, 0.53 / 0.52 s to move (the start ramps up over 1 s), at rest
    // 3.3x / 3.0x more precise, the 3 s after the start 1.12x / 1.14x less (the price of the rest hypothesis).
    EXPECT_LT(with.restWhileMoving, 0.01) << sigmaR;
    EXPECT_LT(with.secondsToRest, 1.5) << sigmaR;
    EXPECT_LT(with.secondsToMove, 1.0) << sigmaR;
    EXPECT_LT(with.rmsAtRest, 0.5 * without.rmsAtRest) << sigmaR;
    EXPECT_LT(with.rmsAfterStart, 1.3 * without.rmsAfterStart) << sigmaR;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// The default configuration: the quiet Singer model, one adaptive harmonic model and the rest model.

TEST(TargetMotionEstimatorDefaults, DefaultsAreTheFlightConfiguration)
{
  const vpTargetMotionEstimatorConfig cfg;
  EXPECT_NO_THROW(cfg.validate());
  EXPECT_EQ(cfg.tau, 1.0);
  EXPECT_EQ(cfg.sigmaAcceleration, 6.0);
  EXPECT_EQ(cfg.sigmaAccelerationQuiet, 2.0);
  EXPECT_EQ(cfg.motionModel, vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC);
  EXPECT_EQ(cfg.sigmaJerkHarmonic, 1.0);
  EXPECT_TRUE(cfg.adaptiveFrequency);
  EXPECT_EQ(cfg.manoeuvreFrequencies, std::vector<double>({1.0}));
  EXPECT_EQ(cfg.frequencyTimeConstant, 4.0);
  EXPECT_TRUE(cfg.interactingModels);
  EXPECT_TRUE(cfg.restModel);
  EXPECT_EQ(cfg.sigmaDriftRest, 0.01);
  EXPECT_EQ(cfg.restEntryRate, 1e-4);
  const vpTargetMotionEstimator e;
  EXPECT_EQ(e.getManoeuvreFrequency(), 1.0);
}

TEST(TargetMotionEstimatorDefaults, ResetAndSetConfigRestartTheFilter)
{
  // A replay after reset() or setConfig() gives exactly what a new estimator gives: the adapted frequency, the mode
  // probabilities and the history are all forgotten.
  Script s;
  s.cfg = vpTargetMotionEstimatorConfig();
  std::vector<Measurement> z;
  for (int k = 0; k < 80; ++k)
    z.push_back(s.meas(k));
  auto replay = [&](vpTargetMotionEstimator &e) {
    for (int k = 0; k < 80; ++k) {
      s.propagate(e, k);
      e.update(z[k].n, z[k].r, k % 5 == 0 && k > 5 ? 2u : 0u);
    }
  };
  vpTargetMotionEstimator fresh(s.cfg), reused(s.cfg), reconfigured(s.cfg);
  replay(fresh);
  const Snapshot expected(fresh);
  const double frequency = fresh.getManoeuvreFrequency(), rest = fresh.getRestProbability();
  replay(reused);
  reused.reset();
  EXPECT_FALSE(reused.isInitialised());
  EXPECT_EQ(reused.getManoeuvreFrequency(), 1.0);
  replay(reused);
  EXPECT_TRUE(Snapshot(reused) == expected);
  EXPECT_EQ(reused.getManoeuvreFrequency(), frequency);
  EXPECT_EQ(reused.getRestProbability(), rest);
  vpTargetMotionEstimatorConfig other = singerImmConfig();
  reconfigured.setConfig(other);
  replay(reconfigured);
  reconfigured.setConfig(s.cfg);
  replay(reconfigured);
  EXPECT_TRUE(Snapshot(reconfigured) == expected);
  EXPECT_EQ(reconfigured.getManoeuvreFrequency(), frequency);
  // An invalid configuration is refused and changes nothing.
  vpTargetMotionEstimatorConfig bad;
  bad.manoeuvreFrequencies = {1.0, 0.0}; // adaptiveFrequency needs frequencies > 0
  EXPECT_THROW(reconfigured.setConfig(bad), vpException);
  EXPECT_TRUE(Snapshot(reconfigured) == expected);
}

namespace {
/*!
  NEES of [p, v_T] of the default filter on \p target seen by vpCameraSensorModel (1 px, 3 % of the range, the
  filter's own noise) from a vehicle following 3 m behind, over \p runs seeds of 20 s, from t = 5 s (after the
  frequency estimate has settled): the mean over runs and steps, and the fraction of the steps above the 99 %
  quantile of chi-square(6).
*/
FlightResult defaultFilterNees(const vpSimulatedTarget &target, int runs, const char *name)
{
  const vpTargetMotionEstimatorConfig cfg;
  FlightResult mean;
  for (int m = 0; m < runs; ++m) {
    const FlightResult r = fly(cfg, target, 20.0, 0, false, 50u + static_cast<unsigned int>(m), 1.0, 0.03, 5.0);
    mean.neesMean += r.neesMean / runs;
    mean.neesAbove99 += r.neesAbove99 / runs;
    mean.rmsPosition += r.rmsPosition / runs;
    mean.rmsVelocity += r.rmsVelocity / runs;
    mean.rmsRaw += r.rmsRaw / runs;
    mean.meanStdPosition += r.meanStdPosition / runs;
    mean.meanStdVelocity += r.meanStdVelocity / runs;
  }
  std::printf(
      "[default filter, %s, 1 px / 3 %%, %d runs] NEES [p, v_T] (6 dof): mean %.2f, above the 99 %% quantile "
      "at %.1f %% of the steps | RMS position %.3f m (raw %.3f m, filter std %.3f m), velocity %.3f m/s (filter "
      "std %.3f m/s)\n",
      name, runs, mean.neesMean, 100.0 * mean.neesAbove99, mean.rmsPosition, mean.rmsRaw, mean.meanStdPosition,
      mean.rmsVelocity, mean.meanStdVelocity);
  return mean;
}

//! The filter's covariance covers its error: a consistent filter averages a NEES of 6 (6 dof) and exceeds the 99 %
//! quantile at 1 % of the steps; the bounds leave 25 % on the mean and 3 % on the tail for the deterministic motion
//! the models only approximate. And it is not uselessly pessimistic (a covariance 6 times too large in every
//! direction would average 1), and it filters: the position error is below that of the raw converted measurement.
void expectCovers(const FlightResult &r)
{
  EXPECT_LT(r.neesMean, 1.25 * 6.0);
  EXPECT_GT(r.neesMean, 1.0);
  EXPECT_LT(r.neesAbove99, 0.03);
  EXPECT_LT(r.rmsPosition, r.rmsRaw);
}
} // namespace

TEST(TargetMotionEstimatorDefaults, ConsistentOnAGate)
{
  vpColVector p0(3, 0.0);
  p0[2] = 1.0;
  const FlightResult r = defaultFilterNees(vpSimulatedTarget::gate(p0, 1.5, 2.0), 6, "gate 1.5 m, 2 m/s");
  expectCovers(r);
}

TEST(TargetMotionEstimatorDefaults, ConsistentOnATargetAtRest)
{
  vpColVector p0(3, 0.0);
  p0[2] = 1.0;
  const FlightResult r = defaultFilterNees(vpSimulatedTarget::stationary(p0), 6, "target at rest");
  expectCovers(r);
}
