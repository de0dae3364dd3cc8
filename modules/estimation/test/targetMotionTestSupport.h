/*
 * Test support of the vpTargetMotionEstimator tests: conversions, simulated truths (Singer, jerk and harmonic
 * processes, the camera's bearing and range), the Monte-Carlo consistency runs and the scenario flights.
 * GPL-2.0-or-later.
 */
#ifndef TARGET_MOTION_TEST_SUPPORT_H
#define TARGET_MOTION_TEST_SUPPORT_H

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/estimation/vpTargetMotionEstimator.h>
#include <visp3/quadrotor/vpSimulatedTarget.h>

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Status = vpTargetMotionEstimator::vpUpdateStatus;

vpColVector col(const Vec3 &v);
Vec3 eig(const vpColVector &c);
//! The R x C Eigen copy of a ViSP matrix (indexed A[i][j]).
template <int R, int C, typename M> Eigen::Matrix<double, R, C> eigOf(const M &A)
{
  Eigen::Matrix<double, R, C> E;
  for (unsigned int i = 0; i < R; ++i)
    for (unsigned int j = 0; j < C; ++j)
      E(i, j) = A[i][j];
  return E;
}
Mat3 eig(const vpRotationMatrix &R);
Mat9 eig9(const vpMatrix &P);
//! [p, v_T, a_T] of the combined estimate.
Vec9 stateOf(const vpTargetMotionEstimator &e);

//! Vehicle attitude from yaw, pitch, roll (R = Rz Ry Rx), as a ViSP rotation and quaternion.
struct Attitude
{
  vpRotationMatrix R;
  vpQuaternionVector q;
};
Attitude attitude(double yaw, double pitch, double roll);

/*!
  The two-model Singer IMM: a quiet (sigma_a = 0.3 m/s^2) and a manoeuvring (sigmaAcceleration = 6 m/s^2) Singer
  acceleration model, no rest model, harmonic frequencies 0.7 and 1.4 rad/s fixed (used when a test switches to
  MOTION_MANOEUVRE_HARMONIC). The configuration of the tests of the Singer models, the IMM machinery, latency,
  gating and bad input.
*/
vpTargetMotionEstimatorConfig singerImmConfig();

// Chi-square quantiles (Wilson-Hilferty) for the consistency intervals.
double normalQuantile(double p);
double chiSquareQuantile(double p, double dof);

struct Measurement
{
  vpColVector n;
  double r = 0.0;
  bool valid = false;
};
//! Truth measurement, exactly as vpCameraSensorModel: project, add pixel noise to u and v, multiply the range by
//! max(1e-3, 1 + sigma_r N), bearing from the noisy pixel.
Measurement measure(const vpTargetMotionEstimatorConfig &cfg, const Vec3 &pRel_W, const vpRotationMatrix &R_WB,
                    double sigmaPx, double sigmaR, std::mt19937_64 &rng);
//! Bearing and range of a world relative position \p pRel seen with attitude \p R (noise free).
Measurement exact(const vpTargetMotionEstimatorConfig &cfg, const Vec3 &pRel, const vpRotationMatrix &R);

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

//! The Singer acceleration process per axis sampled exactly: transition in closed form, process noise by composite
//! Simpson quadrature of q g(s) g(s)^T with g(s) = e^{As} G (independent of the estimator's Van Loan method).
struct SingerTruth
{
  Mat3 F, Q, L;
  SingerTruth(double tau, double sigma, double T);
  //! One step of the three axes; x = [p(3), v(3), a(3)].
  void step(Vec9 &x, std::mt19937_64 &rng) const;
};

//! Camera-frame covariance of the converted measurement for bearing n and range r (the documented model).
Mat3 convertedCovariance(const vpTargetMotionEstimatorConfig &cfg, const Vec3 &n, double r);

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
                                 unsigned int seed, bool switchingTruth = false, JerkTruth *jerkTruth = nullptr);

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
                 double sigmaR = 0.03, double neesFrom = 1.0);

//! Feeds \p est a few measurements of a target accelerating along a curve so that x and P are full.
void warmUp(vpTargetMotionEstimator &est, int steps = 30);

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

//! Expects the same combined estimate (and, with \p compareModeProbability, manoeuvre probability) within \p tol.
void expectSameEstimate(const vpTargetMotionEstimator &a, const vpTargetMotionEstimator &b, double tol,
                        bool compareModeProbability = true);

#endif
