#include <visp3/estimation/vpTargetMotionEstimator.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include <visp3/core/vpException.h>

#include "vpTargetBearingRangeMeasurement.h"
#include "vpTargetFrequencyFit.h"
#include "vpTargetInteractingModels.h"
#include "vpTargetModelBank.h"
#include "vpTargetStateHistory.h"

using namespace vpTargetEstimation;

namespace {
bool finite3(const vpColVector &v)
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

void fail(const char *msg)
{
  throw vpException(vpException::badValue, msg);
}

//! Steps between two fits of the target's frequency (adaptiveFrequency).
constexpr long long kFrequencyFitInterval = 5;

//! Square root of the largest eigenvalue of the 3 x 3 block of \p P at (\p i, \p i).
double largestStd(const Mat12 &P, int i)
{
  const Eigen::SelfAdjointEigenSolver<Mat3> es(P.block<3, 3>(i, i), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues()[2]));
}

//! The 3 state entries of the estimate \p e from \p offset; zero without an estimate.
vpColVector stateBlock(const StepRecord *e, unsigned int offset)
{
  vpColVector out(3, 0.0);
  if (e)
    for (unsigned int i = 0; i < 3; ++i)
      out[i] = e->x[offset + i];
  return out;
}
} // namespace

//! The parts of the filter (model bank, IMM, measurement model, history) and the counters of the public class.
struct vpTargetMotionEstimator::Impl
{
  vpTargetMotionEstimatorConfig config;
  ModelBank bank;
  InteractingModels imm;
  BearingRangeMeasurement measurement;
  StateHistory history;
  FrequencyFit frequencyFit;

  long long lastFusedStep = -1;
  double lastNIS = 0.0;
  unsigned int outlierCount = 0;
  unsigned int updateCount = 0;
  unsigned int consecutiveOutliers = 0;
  unsigned int stepsSinceUpdate = 0;

  void configure(const vpTargetMotionEstimatorConfig &cfg)
  {
    cfg.validate();
    // The only steps that can fail after validate() are the allocations (the history, the frequency fit's samples):
    // they come first, so that a failure leaves the object unchanged.
    StateHistory newHistory(cfg.maxLatencySteps + 1);
    FrequencyFit newFit(cfg);
    config = cfg;
    bank.configure(cfg);
    imm.configure(cfg, bank);
    measurement.configure(cfg);
    history.swap(newHistory);
    frequencyFit = std::move(newFit);
    clear();
  }

  void clear()
  {
    history.clear();
    frequencyFit.clear();
    bank.reset();
    lastFusedStep = -1;
    lastNIS = 0.0;
    outlierCount = 0;
    updateCount = 0;
    consecutiveOutliers = 0;
    stepsSinceUpdate = 0;
  }

  //! Prediction from step \p from to the next step \p to, with the vehicle velocities recorded in both.
  void predict(const StepRecord &from, StepRecord &to) const
  {
    const Vec3 u = 0.5 * config.dt * (from.vW + to.vW);
    imm.predict(bank, from, u, to);
  }

  //! Re-propagates the posterior of the step \p ago steps old up to the latest step.
  void repropagate(unsigned int ago)
  {
    for (unsigned int s = ago; s > 0; --s)
      predict(history.at(s), history.at(s - 1));
  }

  /*!
    Initialisation from the converted measurement \p z (covariance \p R). With \p keepMotion (re-initialisation
    of a track), the previous v_T, a_T estimates are kept with their covariance increased by the prior variances:
    after a jump of the measured position, the target's motion is still the best guess, and the added prior lets the
    next measurements correct it; otherwise v_T = a_T = 0 with the prior covariance.
  */
  void initialiseAt(StepRecord &e, const Vec3 &z, const Mat3 &R, bool keepMotion = false) const
  {
    const double sv2 = config.initialVelocityStd * config.initialVelocityStd;
    const double sa2 = config.initialAccelerationStd * config.initialAccelerationStd;
    const bool anyJerk = bank.anyJerk();
    const double sj2 = anyJerk ? config.initialJerkStd * config.initialJerkStd : 0.0;
    if (keepMotion) {
      const Eigen::Matrix<double, 9, 9> Pm = e.P.block<9, 9>(3, 3);
      e.P.setZero();
      e.P.block<9, 9>(3, 3) = Pm;
      e.P.block<3, 3>(3, 3) += sv2 * Mat3::Identity();
      e.P.block<3, 3>(6, 6) += sa2 * Mat3::Identity();
      e.P.block<3, 3>(9, 9) += sj2 * Mat3::Identity();
    } else {
      e.x.setZero();
      e.P.setZero();
      e.P.block<3, 3>(3, 3) = sv2 * Mat3::Identity();
      e.P.block<3, 3>(6, 6) = sa2 * Mat3::Identity();
      e.P.block<3, 3>(9, 9) = sj2 * Mat3::Identity();
    }
    e.x.head<3>() = z;
    e.P.block<3, 3>(0, 0) = R;
    for (int j = 0; j < bank.size(); ++j) {
      e.xm[j] = e.x;
      e.Pm[j] = e.P;
      if (!bank.model(j).hasJerk()) { // an acceleration model carries no jerk
        e.xm[j].tail<3>().setZero();
        e.Pm[j].bottomRows<3>().setZero();
        e.Pm[j].rightCols<3>().setZero();
      }
    }
    InteractingModels::initialProbabilities(bank, e.mu);
    if (anyJerk)
      InteractingModels::combine(bank.size(), e);
    e.hasState = true;
  }

  /*!
    Fuses the measurement (unit bearing \p n, range \p r) into the step \p e that holds an estimate: the NIS of the
    combined estimate is gated; a gated measurement is rejected up to maxConsecutiveOutliers times in a row, then
    re-initialises the track; an accepted one updates each model and the mode probabilities
    (mu_j <- mu_j N(y_j; 0, S_j), normalised).
  */
  vpUpdateStatus fuse(StepRecord &e, const Vec3 &n, double r)
  {
    const Mat3 RWC = measurement.cameraToWorld(e.RWB);
    const Vec3 zW = measurement.position(e.RWB, n, r);
    const double rPred = measurement.range(e.RWB, e.x.head<3>());
    const double rho = rPred > 1e-6 ? rPred : r;
    const Mat3 Rw = measurement.worldCovariance(RWC, n, rho);
    const Vec3 y = zW - e.x.head<3>();
    Eigen::LLT<Mat3> llt;
    if (!BearingRangeMeasurement::factorInnovation(e.P, Rw, llt))
      fail("vpTargetMotionEstimator::update: innovation covariance is not positive definite");
    const double nis = y.dot(llt.solve(y));
    // The gate is the union of the combined estimate's and every model's: a measurement is an outlier only when no
    // model explains it. Gated on the combined estimate alone, a confident model that is wrong (the rest model as a
    // swinging target turns) rejects the measurements that the manoeuvring models expect.
    BearingRangeMeasurement::ModelInnovations in;
    if (!BearingRangeMeasurement::modelInnovations(bank.size(), zW, Rw, e, in))
      fail("vpTargetMotionEstimator::update: innovation covariance is not positive definite");
    vpUpdateStatus status;
    if (std::min(nis, in.smallestNIS()) > config.gateThreshold) {
      if (consecutiveOutliers < config.maxConsecutiveOutliers) {
        ++consecutiveOutliers;
        ++outlierCount;
        lastNIS = nis;
        return UPDATE_REJECTED_OUTLIER;
      }
      initialiseAt(e, zW, measurement.worldCovariance(RWC, n, r), true);
      status = UPDATE_REINITIALISED;
    } else {
      double logLik[kMaxModels] = {};
      measurement.updateModels(in, zW, Rw, RWC, n, rho, e, logLik);
      InteractingModels::updateProbabilities(bank.size(), logLik, e.mu);
      InteractingModels::combine(bank.size(), e);
      status = UPDATE_ACCEPTED;
    }
    lastNIS = nis;
    consecutiveOutliers = 0;
    return status;
  }
};

vpTargetMotionEstimator::vpTargetMotionEstimator() : m_impl(new Impl)
{
  m_impl->configure(m_impl->config);
}

vpTargetMotionEstimator::vpTargetMotionEstimator(const vpTargetMotionEstimatorConfig &config) : m_impl(new Impl)
{
  m_impl->configure(config);
}

vpTargetMotionEstimator::vpTargetMotionEstimator(const vpTargetMotionEstimator &other) : m_impl(new Impl(*other.m_impl))
{
}

vpTargetMotionEstimator &vpTargetMotionEstimator::operator=(const vpTargetMotionEstimator &other)
{
  if (this != &other)
    m_impl.reset(new Impl(*other.m_impl));
  return *this;
}

vpTargetMotionEstimator::vpTargetMotionEstimator(vpTargetMotionEstimator &&other) noexcept = default;
vpTargetMotionEstimator &vpTargetMotionEstimator::operator=(vpTargetMotionEstimator &&other) noexcept = default;
vpTargetMotionEstimator::~vpTargetMotionEstimator() = default;

void vpTargetMotionEstimator::setConfig(const vpTargetMotionEstimatorConfig &config)
{
  m_impl->configure(config);
}

const vpTargetMotionEstimatorConfig &vpTargetMotionEstimator::getConfig() const
{
  return m_impl->config;
}

void vpTargetMotionEstimator::propagate(const vpColVector &v_W, const vpQuaternionVector &q_WB)
{
  if (v_W.size() != 3 || !finite3(v_W))
    fail("vpTargetMotionEstimator::propagate: v_W must be a finite 3-vector");
  if (q_WB.size() != 4)
    fail("vpTargetMotionEstimator::propagate: q_WB must have 4 components");
  const double qx = q_WB.x(), qy = q_WB.y(), qz = q_WB.z(), qw = q_WB.w();
  const double qn = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (!std::isfinite(qn) || std::fabs(qn - 1.0) > 1e-3)
    fail("vpTargetMotionEstimator::propagate: q_WB must be a finite unit quaternion (| |q| - 1 | <= 1e-3)");
  const double x = qx / qn, y = qy / qn, z = qz / qn, w = qw / qn;
  Mat3 R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), 2 * (x * y + z * w), 1 - 2 * (x * x + z * z),
      2 * (y * z - x * w), 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);

  Impl &d = *m_impl;
  const bool first = d.history.count() == 0;
  StepRecord &e = d.history.advance();
  e.vW = Vec3(v_W[0], v_W[1], v_W[2]);
  e.RWB = R;
  e.sW.setZero();
  if (first)
    return;
  ++d.stepsSinceUpdate;
  const StepRecord &prev = d.history.at(1);
  e.sW = prev.sW + 0.5 * d.config.dt * (prev.vW + e.vW);
  if (d.bank.adaptive() && d.history.step() % kFrequencyFitInterval == 0) {
    double w = 0.0;
    if (d.frequencyFit.fit(d.history.step(), w))
      d.bank.setFittedFrequency(w);
  }
  if (prev.hasState)
    d.predict(prev, e);
}

vpTargetMotionEstimator::vpUpdateStatus vpTargetMotionEstimator::update(const vpColVector &n_C, double r,
                                                                        unsigned int stepsAgo)
{
  Impl &d = *m_impl;
  if (n_C.size() != 3 || !finite3(n_C))
    fail("vpTargetMotionEstimator::update: n_C must be a finite 3-vector");
  const double nn = std::sqrt(n_C[0] * n_C[0] + n_C[1] * n_C[1] + n_C[2] * n_C[2]);
  if (!(nn > 1e-12))
    fail("vpTargetMotionEstimator::update: n_C must not be zero");
  const Vec3 n(n_C[0] / nn, n_C[1] / nn, n_C[2] / nn);
  if (!(n[2] > 1e-6))
    fail("vpTargetMotionEstimator::update: n_C must point in front of the camera (n_z > 0)");
  if (!std::isfinite(r) || !(r > 0.0) || r > 1e6)
    fail("vpTargetMotionEstimator::update: r must be finite, > 0 and <= 1e6");
  if (d.history.count() == 0)
    fail("vpTargetMotionEstimator::update: no vehicle attitude recorded yet (call propagate() first)");
  if (stepsAgo > d.history.kept())
    return UPDATE_TOO_OLD;
  const long long measStep = d.history.step() - static_cast<long long>(stepsAgo);
  if (measStep < d.lastFusedStep)
    return UPDATE_TOO_OLD;

  StepRecord &e = d.history.at(stepsAgo);
  // Every measurement, also one the gate will reject: the fit weighs them all alike and is not fooled by one.
  d.frequencyFit.add(measStep, d.measurement.position(e.RWB, n, r) + e.sW);
  vpUpdateStatus status;
  if (!e.hasState) {
    const Mat3 RWC = d.measurement.cameraToWorld(e.RWB);
    d.initialiseAt(e, d.measurement.position(e.RWB, n, r), d.measurement.worldCovariance(RWC, n, r));
    d.lastNIS = 0.0;
    d.consecutiveOutliers = 0;
    status = UPDATE_INITIALISED;
  } else {
    status = d.fuse(e, n, r);
    if (status == UPDATE_REJECTED_OUTLIER)
      return status;
  }
  d.repropagate(stepsAgo);
  d.lastFusedStep = measStep;
  d.stepsSinceUpdate = stepsAgo;
  ++d.updateCount;
  return status;
}

void vpTargetMotionEstimator::reset()
{
  m_impl->clear();
}

bool vpTargetMotionEstimator::isInitialised() const
{
  return m_impl->history.current() != nullptr;
}

bool vpTargetMotionEstimator::isTrustworthy() const
{
  if (!isInitialised())
    return false;
  const vpColVector p = getRelativePosition();
  const double range = std::sqrt(p.sumSquare());
  return getPositionStd() <= std::max(m_impl->config.maxPositionStd, m_impl->config.maxRelativePositionStd * range);
}

double vpTargetMotionEstimator::getManoeuvreFrequency() const
{
  return m_impl->bank.centreFrequency();
}

double vpTargetMotionEstimator::getRestProbability() const
{
  const StepRecord *e = m_impl->history.current();
  const int rest = m_impl->bank.restIndex();
  return (e && rest >= 0) ? e->mu[rest] : 0.0;
}

vpColVector vpTargetMotionEstimator::getRelativePosition() const
{
  return stateBlock(m_impl->history.current(), 0);
}

vpColVector vpTargetMotionEstimator::getTargetVelocity() const
{
  return stateBlock(m_impl->history.current(), 3);
}

vpColVector vpTargetMotionEstimator::getTargetAcceleration() const
{
  return stateBlock(m_impl->history.current(), 6);
}

vpMatrix vpTargetMotionEstimator::getCovariance() const
{
  vpMatrix out(9, 9, 0.0);
  if (const StepRecord *e = m_impl->history.current())
    for (unsigned int i = 0; i < 9; ++i)
      for (unsigned int j = 0; j < 9; ++j)
        out[i][j] = e->P(i, j);
  return out;
}

double vpTargetMotionEstimator::getPositionStd() const
{
  const StepRecord *e = m_impl->history.current();
  return e ? largestStd(e->P, 0) : std::numeric_limits<double>::infinity();
}

double vpTargetMotionEstimator::getVelocityStd() const
{
  const StepRecord *e = m_impl->history.current();
  return e ? largestStd(e->P, 3) : std::numeric_limits<double>::infinity();
}

void vpTargetMotionEstimator::getLineOfSightStd(double &sigmaPosition, double &sigmaVelocity) const
{
  sigmaPosition = sigmaVelocity = std::numeric_limits<double>::infinity();
  const StepRecord *e = m_impl->history.current();
  if (!e)
    return;
  const Vec3 p = e->x.head<3>();
  const double r = p.norm();
  if (!(r > 0.0))
    return;
  const Vec3 u = p / r;
  sigmaPosition = std::sqrt(std::max(0.0, u.dot(e->P.block<3, 3>(0, 0) * u)));
  sigmaVelocity = std::sqrt(std::max(0.0, u.dot(e->P.block<3, 3>(3, 3) * u)));
}

vpMatrix vpTargetMotionEstimator::predictTargetMotion(unsigned int N, double dt) const
{
  if (!std::isfinite(dt) || !(dt > 0.0))
    fail("vpTargetMotionEstimator::predictTargetMotion: dt must be finite and > 0");
  if (N > 100000)
    fail("vpTargetMotionEstimator::predictTargetMotion: N must be <= 100000");
  vpMatrix out(N + 1, 6, 0.0);
  const StepRecord *e = m_impl->history.current();
  if (!e)
    return out;
  const ModelBank &bank = m_impl->bank;
  const double a = bank.alpha();
  bool allAcceleration = true;
  for (int j = 0; j < bank.size(); ++j)
    allAcceleration = allAcceleration && bank.model(j).kind == ModelSpec::ACCELERATION;
  if (allAcceleration) { // Singer acceleration: the closed form of its mean on the combined estimate
    for (unsigned int k = 0; k <= N; ++k) {
      const double t = k * dt;
      const double c1 = singerC1(a, t), c2 = singerC2(a, t);
      for (unsigned int i = 0; i < 3; ++i) {
        const double v0 = e->x[3 + i], a0 = e->x[6 + i];
        out[k][i] = v0 * t + a0 * c2;
        out[k][3 + i] = v0 + a0 * c1;
      }
    }
    return out;
  }
  // Mixture of the models' means, each propagated with its own transition (no mode switch over the horizon). The
  // target's own motion: the state [0, v, a, j] per axis, position = displacement from now.
  for (int j = 0; j < bank.size(); ++j) {
    const double w = bank.size() == 1 ? 1.0 : e->mu[j];
    const Mat4 F = perAxisTransition(bank.model(j), a, dt);
    Mat4 Fk = Mat4::Identity();
    for (unsigned int k = 0; k <= N; ++k) {
      for (unsigned int i = 0; i < 3; ++i) {
        const Eigen::Vector4d s0(0.0, e->xm[j][3 + i], e->xm[j][6 + i], e->xm[j][9 + i]);
        const Eigen::Vector4d sk = Fk * s0;
        out[k][i] += w * sk[0];
        out[k][3 + i] += w * sk[1];
      }
      Fk = F * Fk;
    }
  }
  return out;
}

double vpTargetMotionEstimator::getManoeuvreProbability() const
{
  const StepRecord *e = m_impl->history.current();
  if (!e)
    return 0.0;
  const ModelBank &bank = m_impl->bank;
  if (bank.size() == 1)
    return 1.0;
  double p = 0.0;
  for (int j = 0; j < bank.size(); ++j)
    if (bank.model(j).manoeuvring)
      p += e->mu[j];
  return p;
}

double vpTargetMotionEstimator::getLastNIS() const
{
  return m_impl->lastNIS;
}

unsigned int vpTargetMotionEstimator::getOutlierCount() const
{
  return m_impl->outlierCount;
}

unsigned int vpTargetMotionEstimator::getUpdateCount() const
{
  return m_impl->updateCount;
}

unsigned int vpTargetMotionEstimator::getStepsSinceUpdate() const
{
  return m_impl->stepsSinceUpdate;
}
