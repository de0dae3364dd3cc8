/*
 * Kalman filter of a moving target seen by the camera of a quadrotor: relative position, target velocity and
 * acceleration (IMM of Singer acceleration, jerk or harmonic-acceleration models), delayed measurements, outlier
 * gating. GPL-2.0-or-later.
 */
#ifndef VP_TARGET_MOTION_ESTIMATOR_H
#define VP_TARGET_MOTION_ESTIMATOR_H

#include <memory>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/estimation/vpTargetMotionEstimatorConfig.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpTargetMotionEstimator
  \ingroup group_estimation
  \brief Kalman filter (an Interacting Multiple Model of linear motion models, by default a quiet Singer model, an
  adaptive harmonic model and a rest model: see vpTargetMotionEstimatorConfig) of the target's position relative to
  the vehicle, its velocity and acceleration, from bearing + range measurements of the quadrotor camera (see the page
  \ref target_estimation).

  State, world-aligned axes: \f$x = [p;\ v_T;\ a_T]\f$ with \f$p = p_T - p_{WB}\f$ (target minus body origin),
  \f$v_T\f$, \f$a_T\f$ the target's velocity and acceleration (and the jerk \f$j_T\f$ for the jerk and harmonic
  models). The Singer acceleration model per axis (\f$\alpha = 1/\tau\f$; the other models are discretised the
  same way, see vpTargetMotionEstimatorConfig):
  \f[ \dot p = v_T - v_W,\quad \dot v_T = a_T,\quad \dot a_T = -\alpha a_T + w,\quad
      E[w(t)w(s)] = 2\sigma_a^2\alpha\,\delta(t-s), \f]
  \f$v_W\f$ the vehicle velocity (known input). Exact discretisation over \f$T = dt\f$:
  \f[ x_{k+1} = \Phi x_k - \begin{bmatrix} T (v_{W,k} + v_{W,k+1})/2 \\ 0 \\ 0 \end{bmatrix} + w_k,\quad
      \Phi = \begin{bmatrix} 1 & T & (\alpha T - 1 + e^{-\alpha T})/\alpha^2 \\ 0 & 1 & (1 - e^{-\alpha T})/\alpha
             \\ 0 & 0 & e^{-\alpha T} \end{bmatrix} \otimes I_3, \f]
  \f$w_k \sim N(0, Q)\f$, \f$Q = \int_0^T e^{As} G\, 2\sigma_a^2\alpha\, G^\top e^{A^\top s} ds \otimes I_3\f$ with
  \f$A = [[0,1,0],[0,0,1],[0,0,-\alpha]]\f$, \f$G = (0,0,1)\f$ (Van Loan's matrix exponential, computed once per
  configuration), plus \f$\sigma_v^2 T^2 I_3\f$ on the position block for the noise of the velocity input.

  IMM (Blom and Bar-Shalom; \e interactingModels, default on): the quiet model (index 0), the manoeuvring models
  and the rest model, with Markov switching between them; for two models the transition is
  \f$\Pi = [[1-p, p], [p, 1-p]]\f$, \f$p = 1 - e^{-\lambda T}\f$ (\f$\lambda\f$ = \e modeSwitchRate). Per step: mixing
  (\f$c_j = \sum_i \Pi_{ij}\mu_i\f$, \f$\mu_{i|j} = \Pi_{ij}\mu_i / c_j\f$, model j starts from the moments of \f$\sum_i
  \mu_{i|j} N(x_i, P_i)\f$), each model's prediction, predicted probabilities \f$c\f$; at a measurement, each model's
  update and \f$\mu_j \propto c_j N(y_j; 0, S_j)\f$. Every getter returns the combination
  \f$\hat x = \sum_j \mu_j x_j\f$, \f$P = \sum_j \mu_j (P_j + (x_j - \hat x)(x_j - \hat x)^\top)\f$, and gating,
  re-initialisation and isTrustworthy() work on it. With \e interactingModels false, the single manoeuvring model.

  Measurement (converted to a position, \f$H = [I\ 0\ 0]\f$): bearing \f$n_C\f$ and range \f$r\f$ give
  \f$z = R_{WB}(R_{BC}\, n_C\, r + p_{BC})\f$, \f$R_{WB}\f$ the attitude recorded for the step the image was taken.
  With \f$m = n_C / n_{C,z} = (x, y, 1)\f$ and \f$\sigma_x = \sigma_{px}/f_x\f$, \f$\sigma_y = \sigma_{px}/f_y\f$:
  \f[ R = R_{WC}\Big(\frac{\rho^2}{\|m\|^2}(I - nn^\top)(\sigma_x^2 e_x e_x^\top + \sigma_y^2 e_y e_y^\top)
      (I - nn^\top) + \sigma_r^2 \rho^2 nn^\top\Big) R_{WC}^\top,\quad R_{WC} = R_{WB} R_{BC}, \f]
  evaluated at the measured bearing \f$n = n_C\f$ and, once initialised, at the predicted range \f$\rho =
  \|R_{BC}^\top(R_{WB}^\top \hat p - p_{BC})\|\f$ (the measured range at initialisation): a covariance scaled
  by the measured range weights short readings more and biases the estimate towards the camera. The remaining
  correlation between R (through the measured bearing) and the measurement error is removed to first order from the
  updated mean (see \ref target_estimation).

  Update: innovation of the combined estimate \f$y = z - p\f$, \f$S = P_{pp} + R\f$, \f$\text{NIS} = y^\top
  S^{-1} y\f$ (getLastNIS()); gated (state unchanged) when it falls outside the union of the gates: when this NIS and
  every model's own \f$y_j^\top S_j^{-1} y_j\f$ exceed \e gateThreshold (a confident model that is wrong, e.g. the
  rest model as a swinging target turns, cannot reject what a manoeuvring model explains); after \e
  maxConsecutiveOutliers consecutive gated measurements, the next gated one re-initialises the track: p from it, the
  previous combined \f$v_T, a_T\f$ kept with the prior variances added, every model set to that, mode probabilities back
  to the prior (0.5 for the manoeuvring models together, 0 for the rest model, the quiet model the remainder). An
  accepted measurement updates each model (Joseph form, R evaluated once at the combined prediction).

  Latency: a ring buffer keeps, for the last \e maxLatencySteps + 1 steps, the posteriors (x, P) of every model, the
  mode probabilities, \f$v_W\f$ and \f$R_{WB}\f$; a measurement \e stepsAgo steps old is fused at its own time and
  the state is re-propagated to now with the recorded inputs. Measurements must arrive in time order; one older than the
  last fused measurement is dropped (UPDATE_TOO_OLD).

  Bad input (non-finite values, wrong sizes, zero bearing or one not in front of the camera, range <= 0 or > 1e6,
  a quaternion whose norm differs from 1 by more than 1e-3, an update before the first propagate()) throws
  vpException::badValue and leaves the estimator unchanged.

  \code
  vpTargetMotionEstimatorConfig cfg;           // dt = 0.05 s, front camera, 1 px / 3 % noise, IMM (quiet,
                                               // adaptive harmonic, rest)
  vpTargetMotionEstimator estimator(cfg);
  // every control step, with the vehicle state of that step:
  estimator.propagate(v_W, q_WB);
  if (detection)                               // taken 'latency' steps ago
    estimator.update(bearing_C, range, latency);
  if (estimator.isTrustworthy()) {
    vpColVector p = estimator.getRelativePosition();   // target minus body origin, world axes
    vpColVector vT = estimator.getTargetVelocity();
    vpMatrix future = estimator.predictTargetMotion(20, cfg.dt); // 21 x 6: displacement, velocity
  }
  \endcode
*/
class VISPNMPC_EXPORT vpTargetMotionEstimator
{
public:
  //! Outcome of update().
  enum vpUpdateStatus
  {
    UPDATE_INITIALISED,      //!< first measurement: the filter was initialised from it
    UPDATE_ACCEPTED,         //!< fused (NIS within the gate)
    UPDATE_REJECTED_OUTLIER, //!< NIS above the gate: rejected and counted, state unchanged
    UPDATE_REINITIALISED,    //!< gated after maxConsecutiveOutliers rejections: the filter restarted from it
    UPDATE_TOO_OLD           //!< older than the kept history or than the last fused measurement: dropped
  };

  //! Estimator with the default configuration.
  vpTargetMotionEstimator();
  //! Estimator with \p config. \exception vpException::badValue if \p config is invalid.
  explicit vpTargetMotionEstimator(const vpTargetMotionEstimatorConfig &config);
  //! Deep copy (configuration, history and state).
  vpTargetMotionEstimator(const vpTargetMotionEstimator &other);
  //! Deep copy (configuration, history and state).
  vpTargetMotionEstimator &operator=(const vpTargetMotionEstimator &other);
  //! Move.
  vpTargetMotionEstimator(vpTargetMotionEstimator &&other) noexcept;
  //! Move.
  vpTargetMotionEstimator &operator=(vpTargetMotionEstimator &&other) noexcept;
  ~vpTargetMotionEstimator();

  /*!
    Validates and sets the configuration, recomputes the discrete model, allocates the history and resets the
    estimator (as reset()). \exception vpException::badValue if \p config is invalid (estimator unchanged).
  */
  void setConfig(const vpTargetMotionEstimatorConfig &config);
  //! Current configuration.
  const vpTargetMotionEstimatorConfig &getConfig() const;

  /*!
    Advances one step of dt to the new time. \p v_W (3, world, m/s) and \p q_WB (Hamilton, x y z w, maps B into W)
    are the vehicle's velocity and attitude at the new time; both are recorded for delayed measurements. The very
    first call only records them (there is no previous velocity to integrate); before initialisation no state is
    propagated. No allocation.
    \exception vpException::badValue on a non-finite or wrongly sized input or \f$|\,\|q\| - 1| > 10^{-3}\f$.
  */
  void propagate(const vpColVector &v_W, const vpQuaternionVector &q_WB);

  /*!
    Fuses a bearing \p n_C (3, camera frame, normalised here; must satisfy \f$n_z > 0\f$) and range \p r [m]
    measured \p stepsAgo control steps before the current time (0 = the time of the latest propagate()), using the
    vehicle attitude recorded for that step. The state is restored to that time, updated, and re-propagated to now
    with the recorded inputs. The first measurement initialises every model: p from it (covariance R),
    \f$v_T = a_T = 0\f$ with the prior stds of the configuration, the prior mode probabilities.
    \return the outcome; UPDATE_TOO_OLD when \p stepsAgo exceeds the kept history (min(steps recorded - 1,
    maxLatencySteps)) or the measurement is older than the last fused one (nothing changes).
    \exception vpException::badValue on bad input (see the class description) or before the first propagate();
    the estimator is unchanged.
  */
  vpUpdateStatus update(const vpColVector &n_C, double r, unsigned int stepsAgo = 0);

  //! Forgets the state, the history and the counters (the configuration stays).
  void reset();

  //! True once a measurement has initialised the filter.
  bool isInitialised() const;
  //! Initialised and getPositionStd() <= max(maxPositionStd, maxRelativePositionStd |p|).
  bool isTrustworthy() const;

  /*!
    Probability of the manoeuvring model now (IMM); 1 with \e interactingModels false (its only model is the
    manoeuvring one); 0 before initialisation.
  */
  double getManoeuvreProbability() const;
  /*!
    Probability of the rest model now (vpTargetMotionEstimatorConfig::restModel); 0 without it or before
    initialisation.
  */
  double getRestProbability() const;
  /*!
    Centre frequency of the harmonic models now [rad/s]: the geometric mean of their frequencies (with
    vpTargetMotionEstimatorConfig::adaptiveFrequency, the estimate of the target's frequency once it oscillates);
    0 without harmonic models.
  */
  double getManoeuvreFrequency() const;
  //! \f$p\f$ now (3): target minus body origin, world axes [m]; zero before initialisation.
  vpColVector getRelativePosition() const;
  //! \f$v_T\f$ now (3, world) [m/s]; zero before initialisation.
  vpColVector getTargetVelocity() const;
  //! \f$a_T\f$ now (3, world) [m/s^2]; zero before initialisation.
  vpColVector getTargetAcceleration() const;
  //! Covariance of the combined estimate now (9 x 9, order [p, v_T, a_T]); zero before initialisation.
  vpMatrix getCovariance() const;
  //! Square root of the largest eigenvalue of \f$P_{pp}\f$ [m]; +infinity before initialisation.
  double getPositionStd() const;
  //! Square root of the largest eigenvalue of \f$P_{vv}\f$ (target velocity) [m/s]; +infinity before initialisation.
  double getVelocityStd() const;
  /*!
    Standard deviations along the line of sight \f$ u = p / |p| \f$ now: \e sigmaPosition = \f$ \sqrt{u^T P_{pp} u}
    \f$ [m] (the range's) and \e sigmaVelocity = \f$ \sqrt{u^T P_{vv} u} \f$ [m/s] (the target's closing or receding
    speed's); both +infinity before initialisation or with \f$ p = 0 \f$. No allocation (called every control period).
  */
  void getLineOfSightStd(double &sigmaPosition, double &sigmaVelocity) const;

  /*!
    Mean prediction of the target's own motion over \p N steps of \p dt. With acceleration models only, the closed
    form of the Singer mean, \f$a(t) = a_0 e^{-\alpha t}\f$:
    \f[ v_T(t) = v_0 + a_0 \frac{1 - e^{-\alpha t}}{\alpha},\quad
        d(t) = v_0 t + a_0 \frac{\alpha t - 1 + e^{-\alpha t}}{\alpha^2}; \f]
    with jerk or harmonic models, each model's mean propagated with its own transition \f$e^{A_j t}\f$ (harmonic:
    \f$a(t) = a_0\cos\omega t + (j_0/\omega)\sin\omega t\f$; rest: no motion), weighted by the mode probabilities.
    \return (N+1) x 6, row k = [d(k dt) (3, world, m), v_T(k dt) (3)]; row 0 = [0, v_T]. Zero before
    initialisation.
    \exception vpException::badValue if \p dt is not finite and > 0 or \p N > 100000.
  */
  vpMatrix predictTargetMotion(unsigned int N, double dt) const;

  //! NIS of the last update() that computed one (accepted, rejected or re-initialising); 0 before.
  double getLastNIS() const;
  //! Measurements rejected by the gate (UPDATE_REJECTED_OUTLIER) since reset.
  unsigned int getOutlierCount() const;
  //! Measurements fused into the state (initialised, accepted or re-initialised) since reset.
  unsigned int getUpdateCount() const;
  /*!
    Steps of dt between the time of the last fused measurement and now (a measurement fused with stepsAgo = L
    sets it to L); before the first fused measurement, the steps advanced since the first propagate().
  */
  unsigned int getStepsSinceUpdate() const;

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

#endif
