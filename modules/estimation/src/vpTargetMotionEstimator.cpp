#include <visp3/estimation/vpTargetMotionEstimator.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include <visp3/core/vpException.h>

namespace {
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
// Filter state [p, v_T, a_T, j_T] (12): the relative position, the target's velocity, acceleration and jerk. The
// Singer acceleration model leaves the jerk block at zero (its rows of the transition and noise are zero).
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using Mat123 = Eigen::Matrix<double, 12, 3>;

//! (1 - e^{-a t}) / a, accurate for any a t >= 0.
double singerC1(double alpha, double t)
{
  return -std::expm1(-alpha * t) / alpha;
}

//! (a t - 1 + e^{-a t}) / a^2, accurate for any a t >= 0 (series where the closed form cancels).
double singerC2(double alpha, double t)
{
  const double x = alpha * t;
  if (x < 1e-2)
    return t * t * (0.5 - x / 6.0 + x * x / 24.0 - x * x * x / 120.0 + x * x * x * x / 720.0);
  return (std::expm1(-x) + x) / (alpha * alpha);
}

//! One motion model of the filter, per axis.
struct ModelSpec
{
  enum Kind
  {
    ACCELERATION, //!< Singer acceleration: [p, v, a], a' = -alpha a + w
    JERK,         //!< Singer jerk: [p, v, a, j], j' = -alpha j + w
    HARMONIC,     //!< harmonic acceleration: [p, v, a, j], a'' = -omega^2 a + w (undamped)
    REST          //!< target at rest: [p], p' = w (a random walk of density sigma^2), v = a = j = 0
  };
  Kind kind = ACCELERATION;
  double sigma = 0.0; //!< white noise density 2 sigma^2 alpha on the driven state (a or j); REST: sigma^2 on p
  double omega = 0.0; //!< HARMONIC only [rad/s]
  bool manoeuvring = true; //!< counted by getManoeuvreProbability() (false: the quiet and rest models of an IMM)
  bool hasJerk() const { return kind == JERK || kind == HARMONIC; }
};

//! Per-axis generator of model \p m. The jerk row and column of the acceleration model are zero.
Mat4 perAxisGenerator(const ModelSpec &m, double alpha)
{
  Mat4 A = Mat4::Zero();
  A(0, 1) = 1.0;
  A(1, 2) = 1.0;
  if (m.kind == ModelSpec::ACCELERATION) {
    A(2, 2) = -alpha;
  } else {
    A(2, 3) = 1.0;
    if (m.kind == ModelSpec::JERK)
      A(3, 3) = -alpha;
    else
      A(3, 2) = -m.omega * m.omega;
  }
  return A;
}

//! Per-axis transition exp(A T); the acceleration model's entries in closed form (the jerk block is the identity
//! there, the state is held at zero by its zero covariance and zero initial value).
Mat4 perAxisTransition(const ModelSpec &m, double alpha, double T)
{
  if (m.kind == ModelSpec::REST) {
    Mat4 F = Mat4::Zero();
    F(0, 0) = 1.0;
    return F;
  }
  if (!m.hasJerk()) {
    Mat4 F = Mat4::Zero();
    F(0, 0) = 1.0;
    F(0, 1) = T;
    F(0, 2) = singerC2(alpha, T);
    F(1, 1) = 1.0;
    F(1, 2) = singerC1(alpha, T);
    F(2, 2) = std::exp(-alpha * T);
    return F;
  }
  return (perAxisGenerator(m, alpha) * T).exp();
}

/*!
  Per-axis process noise over T by Van Loan's method: with C = [[-A, G q G^T], [0, A^T]] h,
  expm(C) = [[., Phi^{-1} Q], [0, Phi^T]]. The -A block grows as e^{alpha h}, so it is evaluated on h = T / 2^k with
  alpha h <= 0.5 and doubled exactly k times: Q(2h) = Phi(h) Q(h) Phi(h)^T + Q(h), Phi(2h) = Phi(h)^2. The white
  noise drives the last state of the model (a or j) with spectral density 2 sigma^2 alpha, so that this state's
  stationary std is sigma (Singer models; the undamped harmonic model has no stationary jerk, the density is the
  same). The harmonic model's generator grows as omega, so h also satisfies omega h <= 0.5.
*/
Mat4 perAxisProcessNoise(const ModelSpec &m, double alpha, double T)
{
  if (m.kind == ModelSpec::REST) {
    Mat4 Q = Mat4::Zero();
    Q(0, 0) = m.sigma * m.sigma * T;
    return Q;
  }
  const bool jerk = m.hasJerk();
  const double sigma = m.sigma;
  const double rate = std::max(alpha, m.kind == ModelSpec::HARMONIC ? m.omega : 0.0);
  unsigned int k = 0;
  double h = T;
  while (rate * h > 0.5 && k < 200) {
    h *= 0.5;
    ++k;
  }
  const Mat4 A = perAxisGenerator(m, alpha);
  Mat4 Qc = Mat4::Zero();
  const int driven = jerk ? 3 : 2;
  Qc(driven, driven) = 2.0 * sigma * sigma * alpha;
  Eigen::Matrix<double, 8, 8> C = Eigen::Matrix<double, 8, 8>::Zero();
  C.block<4, 4>(0, 0) = -A * h;
  C.block<4, 4>(0, 4) = Qc * h;
  C.block<4, 4>(4, 4) = A.transpose() * h;
  const Eigen::Matrix<double, 8, 8> E = C.exp();
  Mat4 F = E.block<4, 4>(4, 4).transpose();
  Mat4 Q = F * E.block<4, 4>(0, 4);
  Q = 0.5 * (Q + Q.transpose());
  for (unsigned int i = 0; i < k; ++i) {
    Q = F * Q * F.transpose() + Q;
    F = F * F;
  }
  Q = 0.5 * (Q + Q.transpose());
  if (!jerk) { // exact zeros in the unused jerk block
    Q.row(3).setZero();
    Q.col(3).setZero();
  }
  return Q;
}

//! Kronecker product B (x) I_3, i.e. the per-axis matrix applied to the blocks [p, v_T, a_T, j_T].
Mat12 perAxis(const Mat4 &B)
{
  Mat12 M = Mat12::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      M.block<3, 3>(3 * i, 3 * j) = B(i, j) * Mat3::Identity();
  return M;
}

bool finite3(const vpColVector &v)
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

void fail(const char *msg)
{
  throw vpException(vpException::badValue, msg);
}
} // namespace

struct vpTargetMotionEstimator::Impl
{
  //! Prior probability of the manoeuvring models together (shared equally) at initialisation and re-initialisation.
  static constexpr double priorManoeuvre = 0.5;
  //! Models of the IMM: the quiet one, up to kMaxManoeuvreFrequencies manoeuvring ones, the rest model.
  static constexpr int kMaxModels = vpTargetMotionEstimatorConfig::kMaxModels;

  //! One control step of history.
  struct Entry
  {
    Vec12 x = Vec12::Zero(); // combined (moment-matched) posterior at this step
    Mat12 P = Mat12::Zero(); // its covariance
    Vec12 xm[kMaxModels];    // per-model posteriors (IMM: 0 quiet, 1.. manoeuvring)
    Mat12 Pm[kMaxModels];
    double mu[kMaxModels]; // mode probabilities
    Vec3 vW = Vec3::Zero(); // vehicle velocity at this step
    Mat3 RWB = Mat3::Identity();
    bool hasState = false; // false before the filter was initialised
    Entry()
    {
      for (int j = 0; j < kMaxModels; ++j) {
        xm[j].setZero();
        Pm[j].setZero();
        mu[j] = j == 0 ? 1.0 : 0.0;
      }
    }
  };

  vpTargetMotionEstimatorConfig config;
  double alpha = 1.0;
  ModelSpec model[kMaxModels]; // model j
  Mat12 Phim[kMaxModels];      // transition over dt per model
  Mat12 Qm[kMaxModels];        // process noise per model
  int nModels = 1;
  double Pi[kMaxModels][kMaxModels] = {}; // Markov transition probabilities per step, from model i to model j
  Mat3 RBC = Mat3::Identity();
  Vec3 pBC = Vec3::Zero();
  double sigmaX = 0.0, sigmaY = 0.0;

  // Adaptive frequency (adaptiveFrequency): running moments of the estimated target velocity and acceleration, the
  // bank's centre frequency and each harmonic model's frequency relative to it.
  Vec3 vMean = Vec3::Zero();
  double varV = 0.0, varA = 0.0;
  bool momentsStarted = false;
  double omegaCentre0 = 0.0, omegaCentre = 0.0;
  double omegaRatio[kMaxModels] = {};

  std::vector<Entry> ring; // capacity maxLatencySteps + 1, allocated by configure()
  unsigned int head = 0;   // index of the latest step
  unsigned int count = 0;  // steps recorded (<= ring.size())
  long long step = -1;     // absolute index of the latest step (0 = first propagate())
  long long lastFusedStep = -1;
  double lastNIS = 0.0;
  unsigned int outlierCount = 0;
  unsigned int updateCount = 0;
  unsigned int consecutiveOutliers = 0;
  unsigned int stepsSinceUpdate = 0;

  void configure(const vpTargetMotionEstimatorConfig &cfg)
  {
    cfg.validate();
    // Everything is computed into locals first so that a failure leaves the object unchanged.
    const double a = 1.0 / cfg.tau;
    const bool harmonic = cfg.motionModel == vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
    const int nManoeuvre = harmonic ? static_cast<int>(cfg.manoeuvreFrequencies.size()) : 1;
    const bool rest = cfg.interactingModels && cfg.restModel;
    const int nm = cfg.interactingModels ? 1 + nManoeuvre + (rest ? 1 : 0) : 1;
    // Model 0 is the quiet one of the IMM (the only one without interactingModels: then it is the manoeuvring model),
    // models 1 to nManoeuvre the manoeuvring ones, the last one the rest model (restModel).
    ModelSpec spec[kMaxModels];
    for (int j = 0; j < nm; ++j) {
      ModelSpec &m = spec[j];
      m.manoeuvring = nm == 1 || (j >= 1 && j <= nManoeuvre);
      if (rest && j == nm - 1) {
        m.kind = ModelSpec::REST;
        m.sigma = cfg.sigmaDriftRest;
      } else if (harmonic && m.manoeuvring) {
        m.kind = ModelSpec::HARMONIC;
        m.omega = cfg.manoeuvreFrequencies[static_cast<size_t>(nm == 1 ? 0 : j - 1)];
        m.sigma = cfg.sigmaJerkHarmonic;
      } else if (cfg.motionModel == vpTargetMotionEstimatorConfig::MOTION_SINGER_JERK ||
                 (cfg.motionModel == vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_JERK && m.manoeuvring)) {
        m.kind = ModelSpec::JERK;
        m.sigma = m.manoeuvring ? cfg.sigmaJerk : cfg.sigmaJerkQuiet;
      } else {
        m.kind = ModelSpec::ACCELERATION;
        m.sigma = m.manoeuvring ? cfg.sigmaAcceleration : cfg.sigmaAccelerationQuiet;
      }
    }
    Mat12 Q12[kMaxModels], F12[kMaxModels];
    for (int j = 0; j < nm; ++j)
      modelMatrices(spec[j], a, cfg, F12[j], Q12[j]);
    // The bank's centre: the geometric mean of the harmonic models' frequencies.
    double logSum = 0.0;
    int nHarmonic = 0;
    for (int j = 0; j < nm; ++j)
      if (spec[j].kind == ModelSpec::HARMONIC) {
        logSum += std::log(std::max(spec[j].omega, 1e-6));
        ++nHarmonic;
      }
    const double centre = nHarmonic > 0 ? std::exp(logSum / nHarmonic) : 0.0;
    std::vector<Entry> newRing(cfg.maxLatencySteps + 1);
    Mat3 Rbc;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        Rbc(i, j) = cfg.R_BC[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)];

    config = cfg;
    alpha = a;
    for (int j = 0; j < kMaxModels; ++j) {
      model[j] = spec[j];
      Phim[j] = j < nm ? F12[j] : Mat12::Identity();
      Qm[j] = j < nm ? Q12[j] : Mat12::Zero();
    }
    nModels = nm;
    omegaCentre0 = centre;
    for (int j = 0; j < kMaxModels; ++j)
      omegaRatio[j] = (j < nm && spec[j].kind == ModelSpec::HARMONIC && centre > 0.0) ? spec[j].omega / centre : 0.0;
    // Per step, a model switches to each other model with probability p / (n - 1), p = 1 - exp(-modeSwitchRate dt),
    // n the number of models other than the rest model; into the rest model with 1 - exp(-restEntryRate dt); the
    // rest model switches out to each other model with p / n.
    const double pSwitch = -std::expm1(-cfg.modeSwitchRate * cfg.dt);
    const double pRest = -std::expm1(-cfg.restEntryRate * cfg.dt);
    const int restIndex = rest ? nm - 1 : -1;
    const int n = rest ? nm - 1 : nm;
    for (int i = 0; i < kMaxModels; ++i) {
      double leave = 0.0;
      for (int j = 0; j < kMaxModels; ++j) {
        Pi[i][j] = 0.0;
        if (i != j && i < nm && j < nm) {
          Pi[i][j] = j == restIndex ? pRest : pSwitch / (i == restIndex ? n : n - 1);
          leave += Pi[i][j];
        }
      }
      Pi[i][i] = 1.0 - leave;
    }
    RBC = Rbc;
    pBC = Vec3(cfg.p_BC[0], cfg.p_BC[1], cfg.p_BC[2]);
    sigmaX = cfg.pixelNoise / cfg.cam.get_px();
    sigmaY = cfg.pixelNoise / cfg.cam.get_py();
    ring.swap(newRing);
    clear();
  }

  //! Transition and process noise of model \p m over one step of \p cfg (the vehicle-velocity noise included).
  static void modelMatrices(const ModelSpec &m, double alpha, const vpTargetMotionEstimatorConfig &cfg, Mat12 &F,
                            Mat12 &Q)
  {
    F = perAxis(perAxisTransition(m, alpha, cfg.dt));
    Q = perAxis(perAxisProcessNoise(m, alpha, cfg.dt));
    Q.block<3, 3>(0, 0) += cfg.velocityNoise * cfg.velocityNoise * cfg.dt * cfg.dt * Mat3::Identity();
  }

  //! Moves the harmonic models to \p centre times their configured ratios (their matrices recomputed).
  void setBankCentre(double centre)
  {
    if (!(centre > 0.0) || centre == omegaCentre)
      return;
    omegaCentre = centre;
    for (int j = 0; j < nModels; ++j)
      if (model[j].kind == ModelSpec::HARMONIC) {
        model[j].omega = centre * omegaRatio[j];
        modelMatrices(model[j], alpha, config, Phim[j], Qm[j]);
      }
  }

  /*!
    adaptiveFrequency: for a harmonic motion the acceleration is the velocity's oscillating part turned by 90 deg
    and scaled by omega, so omega^2 = E|a_T|^2 / E|v_T - E v_T|^2. Both moments are exponential averages (time
    constant frequencyTimeConstant) of the combined estimate \p e; once the velocity's oscillating part exceeds
    0.3 m/s RMS, the bank is re-centred on the estimate (clamped to [minManoeuvreFrequency, maxManoeuvreFrequency])
    when it moved by more than 2 %.
  */
  void adaptFrequency(const Entry &e)
  {
    if (!config.adaptiveFrequency || !e.hasState || omegaCentre0 <= 0.0)
      return;
    const Vec3 v = e.x.segment<3>(3), acc = e.x.segment<3>(6);
    if (!momentsStarted) {
      vMean = v;
      momentsStarted = true;
      return;
    }
    const double k = std::min(1.0, config.dt / config.frequencyTimeConstant);
    vMean += k * (v - vMean);
    varV += k * ((v - vMean).squaredNorm() - varV);
    varA += k * (acc.squaredNorm() - varA);
    if (varV < 0.09)
      return;
    const double w = std::min(std::max(std::sqrt(varA / varV), config.minManoeuvreFrequency),
                              config.maxManoeuvreFrequency);
    if (std::fabs(std::log(w / omegaCentre)) > 0.02)
      setBankCentre(w);
  }

  void clear()
  {
    for (Entry &e : ring)
      e = Entry();
    vMean.setZero();
    varV = varA = 0.0;
    momentsStarted = false;
    omegaCentre = 0.0; // 0 without harmonic models, else back to where the bank was configured
    setBankCentre(omegaCentre0);
    head = 0;
    count = 0;
    step = -1;
    lastFusedStep = -1;
    lastNIS = 0.0;
    outlierCount = 0;
    updateCount = 0;
    consecutiveOutliers = 0;
    stepsSinceUpdate = 0;
  }

  unsigned int indexAgo(unsigned int ago) const
  {
    const unsigned int cap = static_cast<unsigned int>(ring.size());
    return (head + cap - ago) % cap;
  }

  const Entry *current() const { return (count > 0 && ring[head].hasState) ? &ring[head] : nullptr; }

  //! Combined estimate of \p e: mean and covariance of the mixture of its models (a copy with one model).
  void combine(Entry &e) const
  {
    if (nModels == 1) {
      e.x = e.xm[0];
      e.P = e.Pm[0];
      return;
    }
    e.x.setZero();
    for (int j = 0; j < nModels; ++j)
      e.x += e.mu[j] * e.xm[j];
    e.P.setZero();
    for (int j = 0; j < nModels; ++j) {
      const Vec12 d = e.xm[j] - e.x;
      e.P += e.mu[j] * (e.Pm[j] + d * d.transpose());
    }
    e.P = 0.5 * (e.P + e.P.transpose());
  }

  /*!
    Prediction from entry \p from to entry \p to (the next step), with the inputs recorded in both. IMM: mixing
    first (model j starts from the mixture of the models weighted by mu_{i|j} = Pi_ij mu_i / c_j, c_j = sum_i Pi_ij
    mu_i), then each model's Singer prediction; the predicted mode probabilities are c.
  */
  void predict(const Entry &from, Entry &to) const
  {
    const Vec3 u = 0.5 * config.dt * (from.vW + to.vW);
    if (nModels == 1) {
      to.xm[0] = Phim[0] * from.xm[0];
      to.xm[0].head<3>() -= u;
      to.Pm[0] = Phim[0] * from.Pm[0] * Phim[0].transpose() + Qm[0];
      to.Pm[0] = 0.5 * (to.Pm[0] + to.Pm[0].transpose());
      to.mu[0] = 1.0;
      to.mu[1] = 0.0;
    } else {
      double c[kMaxModels];
      for (int j = 0; j < nModels; ++j) {
        c[j] = 0.0;
        for (int i = 0; i < nModels; ++i)
          c[j] += Pi[i][j] * from.mu[i];
        Vec12 x0 = Vec12::Zero();
        Mat12 P0 = Mat12::Zero();
        if (c[j] > 1e-300) {
          double w[kMaxModels];
          for (int i = 0; i < nModels; ++i) {
            w[i] = Pi[i][j] * from.mu[i] / c[j];
            x0 += w[i] * from.xm[i];
          }
          for (int i = 0; i < nModels; ++i) {
            const Vec12 di = from.xm[i] - x0;
            P0 += w[i] * (from.Pm[i] + di * di.transpose());
          }
        } else { // no probability flows into model j: it keeps its own estimate
          x0 = from.xm[j];
          P0 = from.Pm[j];
        }
        if (!model[j].hasJerk()) { // an acceleration model carries no jerk: drop what the mixing brought in
          x0.tail<3>().setZero();
          P0.bottomRows<3>().setZero();
          P0.rightCols<3>().setZero();
        }
        to.xm[j] = Phim[j] * x0;
        to.xm[j].head<3>() -= u;
        to.Pm[j] = Phim[j] * P0 * Phim[j].transpose() + Qm[j];
        to.Pm[j] = 0.5 * (to.Pm[j] + to.Pm[j].transpose());
      }
      double sc = 0.0;
      for (int j = 0; j < nModels; ++j)
        sc += c[j];
      for (int j = 0; j < nModels; ++j)
        to.mu[j] = c[j] / sc;
    }
    combine(to);
    to.hasState = true;
  }

  //! Re-propagates the posterior of the entry \p ago steps old up to the latest step.
  void repropagate(unsigned int ago)
  {
    for (unsigned int s = ago; s > 0; --s)
      predict(ring[indexAgo(s)], ring[indexAgo(s - 1)]);
  }

  /*!
    Camera-frame covariance of the converted measurement r n for the bearing \p n and range \p rho:
    rho^2 n_z^2 (I - nn^T) D (I - nn^T) + (sigma_r rho)^2 nn^T, D = diag(sigma_x^2, sigma_y^2, 0).
    With \p dm >= 0, instead its derivative with respect to the normalised image coordinate dm (0: x, 1: y), the
    bearing moving by dn = n_z (I - nn^T) e_dm.
  */
  Mat3 cameraCovariance(const Vec3 &n, double rho, int dm = -1) const
  {
    const Mat3 nnT = n * n.transpose();
    const Mat3 Pt = Mat3::Identity() - nnT;
    Mat3 D = Mat3::Zero();
    D(0, 0) = sigmaX * sigmaX;
    D(1, 1) = sigmaY * sigmaY;
    const double sr2 = config.rangeNoise * config.rangeNoise * rho * rho;
    if (dm < 0)
      return (rho * n[2]) * (rho * n[2]) * (Pt * D * Pt) + sr2 * nnT;
    const Vec3 dn = n[2] * Pt.col(dm);
    const Mat3 dnnT = dn * n.transpose() + n * dn.transpose();
    return rho * rho * (2.0 * n[2] * dn[2] * (Pt * D * Pt) - n[2] * n[2] * (dnnT * D * Pt + Pt * D * dnnT)) +
           sr2 * dnnT;
  }

  //! World covariance R_WC Rc R_WC^T, symmetrised, with a numerical floor of (1e-6 m)^2.
  Mat3 worldCovariance(const Mat3 &RWC, const Vec3 &n, double rho) const
  {
    Mat3 Rw = RWC * cameraCovariance(n, rho) * RWC.transpose();
    Rw = 0.5 * (Rw + Rw.transpose());
    Rw.diagonal().array() += 1e-12;
    return Rw;
  }

  /*!
    First-order correction of the bias that comes from evaluating R at the measured bearing: the bearing error
    dm (normalised image coordinates, covariance D) tilts the long radial axis of R and moves the converted point
    tangentially by rho n_z (I - nn^T) dm, so the gain K(dm) is correlated with the error it multiplies. To first
    order, E[K(dm) (z - p)] = sum_j dK/dm_j E[dm_j (z - p)] with dK/dm_j = -K (dR/dm_j) S^-1 and
    E[dm_j (z - p)] = rho sigma_j^2 J_j, J_j = n_z (I - nn^T) e_j; the posterior mean is shifted by minus that
    (without it, the spurious range information of the tilted axis pulls the estimate towards the camera by about
    2 sigma_r^2 (1 - K_tangential) of the range).
  */
  Vec12 bearingCorrelationCorrection(const Mat3 &RWC, const Vec3 &n, double rho, const Mat123 &K,
                                    const Eigen::LLT<Mat3> &llt) const
  {
    const Mat3 Pt = Mat3::Identity() - n * n.transpose();
    const double sig2[2] = {sigmaX * sigmaX, sigmaY * sigmaY};
    Vec3 v = Vec3::Zero();
    for (int j = 0; j < 2; ++j) {
      const Mat3 dR = RWC * cameraCovariance(n, rho, j) * RWC.transpose();
      const Vec3 Jj = RWC * (n[2] * Pt.col(j));
      v += rho * sig2[j] * (dR * llt.solve(Jj));
    }
    return K * v;
  }

  /*!
    Initialisation from the converted measurement \p z (covariance \p R). With \p keepMotion (re-initialisation
    of a track), the previous v_T, a_T estimates are kept with their covariance increased by the prior variances:
    after a jump of the measured position, the target's motion is still the best guess, and the added prior lets the
    next measurements correct it; otherwise v_T = a_T = 0 with the prior covariance.
  */
  void initialiseAt(Entry &e, const Vec3 &z, const Mat3 &R, bool keepMotion = false) const
  {
    const double sv2 = config.initialVelocityStd * config.initialVelocityStd;
    const double sa2 = config.initialAccelerationStd * config.initialAccelerationStd;
    bool anyJerk = false;
    for (int j = 0; j < nModels; ++j)
      anyJerk = anyJerk || model[j].hasJerk();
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
    for (int j = 0; j < nModels; ++j) {
      e.xm[j] = e.x;
      e.Pm[j] = e.P;
      if (!model[j].hasJerk()) { // an acceleration model carries no jerk
        e.xm[j].tail<3>().setZero();
        e.Pm[j].bottomRows<3>().setZero();
        e.Pm[j].rightCols<3>().setZero();
      }
    }
    // The manoeuvring models share priorManoeuvre, the quiet model has the rest; the rest model starts at 0: it has
    // to be earned, at restEntryRate (a far target hides its motion in the range noise and would look at rest).
    int nManoeuvring = 0;
    for (int j = 0; j < nModels; ++j)
      nManoeuvring += model[j].manoeuvring ? 1 : 0;
    for (int j = 0; j < nModels; ++j)
      e.mu[j] = nModels == 1 ? 1.0
                             : (model[j].manoeuvring ? priorManoeuvre / nManoeuvring
                                                     : (model[j].kind == ModelSpec::REST ? 0.0 : 1.0 - priorManoeuvre));
    if (anyJerk)
      combine(e);
    e.hasState = true;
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
  const unsigned int cap = static_cast<unsigned int>(d.ring.size());
  const unsigned int prev = d.head;
  const bool first = d.count == 0;
  d.head = first ? 0 : (d.head + 1) % cap;
  if (d.count < cap)
    ++d.count;
  Impl::Entry &e = d.ring[d.head];
  e.vW = Vec3(v_W[0], v_W[1], v_W[2]);
  e.RWB = R;
  e.hasState = false;
  ++d.step;
  if (first)
    return;
  ++d.stepsSinceUpdate;
  if (d.ring[prev].hasState) {
    d.adaptFrequency(d.ring[prev]);
    d.predict(d.ring[prev], e);
  }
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
  if (d.count == 0)
    fail("vpTargetMotionEstimator::update: no vehicle attitude recorded yet (call propagate() first)");

  const unsigned int cap = static_cast<unsigned int>(d.ring.size());
  const unsigned int kept = std::min(d.count, cap) - 1;
  if (stepsAgo > kept)
    return UPDATE_TOO_OLD;
  const long long measStep = d.step - static_cast<long long>(stepsAgo);
  if (measStep < d.lastFusedStep)
    return UPDATE_TOO_OLD;

  Impl::Entry &e = d.ring[d.indexAgo(stepsAgo)];

  // Converted measurement (world). Its covariance is evaluated at the measured bearing and, once initialised, at the
  // predicted range: a covariance scaled by the measured range gives short readings more weight, which biases the
  // estimate towards the camera (by about 2 % of the range at 20 m and 8.8 % range noise). The residual correlation
  // of the covariance with the bearing error is removed to first order by bearingCorrelationCorrection().
  const Mat3 RWC = e.RWB * d.RBC;
  const Vec3 zW = e.RWB * (d.RBC * (n * r) + d.pBC);

  vpUpdateStatus status;
  if (!e.hasState) {
    d.initialiseAt(e, zW, d.worldCovariance(RWC, n, r));
    d.lastNIS = 0.0;
    d.consecutiveOutliers = 0;
    status = UPDATE_INITIALISED;
  } else {
    const double rPred = (d.RBC.transpose() * (e.RWB.transpose() * e.x.head<3>() - d.pBC)).norm();
    const double rho = rPred > 1e-6 ? rPred : r;
    const Mat3 Rw = d.worldCovariance(RWC, n, rho);
    const Vec3 y = zW - e.x.head<3>();
    Mat3 S = e.P.block<3, 3>(0, 0) + Rw;
    S = 0.5 * (S + S.transpose());
    const Eigen::LLT<Mat3> llt(S);
    if (llt.info() != Eigen::Success)
      fail("vpTargetMotionEstimator::update: innovation covariance is not positive definite");
    const double nis = y.dot(llt.solve(y));
    if (nis > d.config.gateThreshold) {
      if (d.consecutiveOutliers < d.config.maxConsecutiveOutliers) {
        ++d.consecutiveOutliers;
        ++d.outlierCount;
        d.lastNIS = nis;
        return UPDATE_REJECTED_OUTLIER;
      }
      d.initialiseAt(e, zW, d.worldCovariance(RWC, n, r), true);
      status = UPDATE_REINITIALISED;
    } else {
      // Per model: K = P H^T S^-1 (H = [I 0 0]), Joseph form, with the same R (evaluated at the combined prediction).
      // Every factorisation is checked before anything is written. IMM: mu_j <- mu_j N(y_j; 0, S_j), normalised.
      Eigen::LLT<Mat3> lltm[Impl::kMaxModels];
      double logLik[Impl::kMaxModels] = {};
      for (int j = 0; j < d.nModels; ++j) {
        Mat3 Sj = e.Pm[j].block<3, 3>(0, 0) + Rw;
        Sj = 0.5 * (Sj + Sj.transpose());
        lltm[j].compute(Sj);
        if (lltm[j].info() != Eigen::Success)
          fail("vpTargetMotionEstimator::update: innovation covariance is not positive definite");
        const Vec3 yj = zW - e.xm[j].head<3>();
        const Mat3 L = lltm[j].matrixL();
        logLik[j] = -0.5 * yj.dot(lltm[j].solve(yj)) - (std::log(L(0, 0)) + std::log(L(1, 1)) + std::log(L(2, 2)));
      }
      for (int j = 0; j < d.nModels; ++j) {
        const Vec3 yj = zW - e.xm[j].head<3>();
        const Mat123 PHt = e.Pm[j].block<12, 3>(0, 0);
        const Mat123 K = lltm[j].solve(PHt.transpose()).transpose();
        e.xm[j] += K * yj + d.bearingCorrelationCorrection(RWC, n, rho, K, lltm[j]);
        Mat12 IKH = Mat12::Identity();
        IKH.block<12, 3>(0, 0) -= K;
        e.Pm[j] = IKH * e.Pm[j] * IKH.transpose() + K * Rw * K.transpose();
        e.Pm[j] = 0.5 * (e.Pm[j] + e.Pm[j].transpose());
      }
      if (d.nModels > 1) {
        double lmax = logLik[0];
        for (int j = 1; j < d.nModels; ++j)
          lmax = std::max(lmax, logLik[j]);
        double w[Impl::kMaxModels], sw = 0.0;
        for (int j = 0; j < d.nModels; ++j) {
          w[j] = e.mu[j] * std::exp(logLik[j] - lmax);
          sw += w[j];
        }
        if (sw > 0.0)
          for (int j = 0; j < d.nModels; ++j)
            e.mu[j] = w[j] / sw;
      }
      d.combine(e);
      status = UPDATE_ACCEPTED;
    }
    d.lastNIS = nis;
    d.consecutiveOutliers = 0;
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
  return m_impl->current() != nullptr;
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
  return m_impl->omegaCentre;
}

double vpTargetMotionEstimator::getRestProbability() const
{
  const Impl::Entry *e = m_impl->current();
  if (!e)
    return 0.0;
  double p = 0.0;
  for (int j = 0; j < m_impl->nModels; ++j)
    if (m_impl->model[j].kind == ModelSpec::REST)
      p += e->mu[j];
  return p;
}

vpColVector vpTargetMotionEstimator::getRelativePosition() const
{
  vpColVector out(3, 0.0);
  if (const Impl::Entry *e = m_impl->current())
    for (unsigned int i = 0; i < 3; ++i)
      out[i] = e->x[i];
  return out;
}

vpColVector vpTargetMotionEstimator::getTargetVelocity() const
{
  vpColVector out(3, 0.0);
  if (const Impl::Entry *e = m_impl->current())
    for (unsigned int i = 0; i < 3; ++i)
      out[i] = e->x[3 + i];
  return out;
}

vpColVector vpTargetMotionEstimator::getTargetAcceleration() const
{
  vpColVector out(3, 0.0);
  if (const Impl::Entry *e = m_impl->current())
    for (unsigned int i = 0; i < 3; ++i)
      out[i] = e->x[6 + i];
  return out;
}

vpMatrix vpTargetMotionEstimator::getCovariance() const
{
  vpMatrix out(9, 9, 0.0);
  if (const Impl::Entry *e = m_impl->current())
    for (unsigned int i = 0; i < 9; ++i)
      for (unsigned int j = 0; j < 9; ++j)
        out[i][j] = e->P(i, j);
  return out;
}

namespace {
//! Square root of the largest eigenvalue of the 3 x 3 block of \p P at (\p i, \p i).
double largestStd(const Mat12 &P, int i)
{
  const Eigen::SelfAdjointEigenSolver<Mat3> es(P.block<3, 3>(i, i), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues()[2]));
}
} // namespace

double vpTargetMotionEstimator::getPositionStd() const
{
  const Impl::Entry *e = m_impl->current();
  return e ? largestStd(e->P, 0) : std::numeric_limits<double>::infinity();
}

double vpTargetMotionEstimator::getVelocityStd() const
{
  const Impl::Entry *e = m_impl->current();
  return e ? largestStd(e->P, 3) : std::numeric_limits<double>::infinity();
}

vpMatrix vpTargetMotionEstimator::predictTargetMotion(unsigned int N, double dt) const
{
  if (!std::isfinite(dt) || !(dt > 0.0))
    fail("vpTargetMotionEstimator::predictTargetMotion: dt must be finite and > 0");
  if (N > 100000)
    fail("vpTargetMotionEstimator::predictTargetMotion: N must be <= 100000");
  vpMatrix out(N + 1, 6, 0.0);
  const Impl::Entry *e = m_impl->current();
  if (!e)
    return out;
  const Impl &d = *m_impl;
  const double a = d.alpha;
  bool allAcceleration = true;
  for (int j = 0; j < d.nModels; ++j)
    allAcceleration = allAcceleration && d.model[j].kind == ModelSpec::ACCELERATION;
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
  for (int j = 0; j < d.nModels; ++j) {
    const double w = d.nModels == 1 ? 1.0 : e->mu[j];
    const Mat4 F = perAxisTransition(d.model[j], a, dt);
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
  const Impl::Entry *e = m_impl->current();
  if (!e)
    return 0.0;
  if (m_impl->nModels == 1)
    return 1.0;
  double p = 0.0;
  for (int j = 0; j < m_impl->nModels; ++j)
    if (m_impl->model[j].manoeuvring)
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
