/*
 * Configuration of vpTargetMotionEstimator (Kalman filter of a moving target seen by the quadrotor camera).
 * GPL-2.0-or-later.
 */
#ifndef VP_TARGET_MOTION_ESTIMATOR_CONFIG_H
#define VP_TARGET_MOTION_ESTIMATOR_CONFIG_H

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/vispnmpc_config.h>

#include <vector>

/*!
  \class vpTargetMotionEstimatorConfig
  \ingroup group_estimation
  \brief All parameters of vpTargetMotionEstimator, with documented defaults.

  Frames: world W z up, body B x forward / y left / z up, camera C (ViSP: z optical axis, x right, y down).
  Units: metres, seconds, pixels.

  Default motion model: an Interacting Multiple Model filter (\e interactingModels) of three models, a quiet Singer
  model, one harmonic manoeuvre model that follows the target's frequency, and a rest model
  (\e motionModel = MOTION_MANOEUVRE_HARMONIC, \e adaptiveFrequency, \e restModel). The IMM weights the models by
  their measurement likelihood and switches between them as a Markov chain (\e modeSwitchRate, \e restEntryRate).
  Why three: a target at rest seen with heavy noise (1.7 px, 8.8 % of range at 20 m) is best averaged over seconds
  (rest model); a slowly drifting one needs little acceleration (quiet model); a gate swung back and forth or a
  weaving path (3-7.4 m/s^2 of lateral acceleration) needs a model whose prediction turns with the target (harmonic
  model). One Singer model cannot do all three: tuned for the manoeuvres, its velocity estimate at rest is so noisy
  that the controller chases it; tuned for rest, its velocity lags by more than 1 m/s in the reversals.

  Quiet model (per world axis, Singer): \f$\dot p = v_T - v_W\f$, \f$\dot v_T = a_T\f$,
  \f$\dot a_T = -a_T/\tau + w\f$ with \f$w\f$ white of spectral density \f$2\sigma_a^2/\tau\f$, so that the
  stationary standard deviation of \f$a_T\f$ is \f$\sigma_a\f$ = \e sigmaAccelerationQuiet (2 m/s^2: the drift of
  a hovering or slowly moving target).

  Harmonic models (MOTION_MANOEUVRE_HARMONIC): one manoeuvring model per entry \f$\omega\f$ of
  \e manoeuvreFrequencies, \f$\dot a_T = j_T\f$, \f$\dot j_T = -\omega^2 a_T + w\f$ (undamped, density
  \f$2\sigma_h^2/\tau\f$, \f$\sigma_h\f$ = \e sigmaJerkHarmonic): the mean prediction
  \f$a_T(t) = a_0\cos\omega t + (j_0/\omega)\sin\omega t\f$ follows a target whose acceleration turns through
  the turn. With \e adaptiveFrequency (default, one model starting at 1 rad/s) the bank follows the target's
  frequency, the maximum-likelihood frequency of a sinusoid fitted to the measured target positions of the last \e
  frequencyWindow seconds (accepted once it explains \e minPeriodicFraction of their variance about a linear drift),
  and one more harmonic model, the periodic model, sits at that frequency with the small jerk noise \e
  sigmaJerkPeriodic, admitted to the IMM once a fit was accepted: for a target that keeps its period it averages
  the range noise over several periods, where \e sigmaJerkHarmonic lets the other model follow a change of the
  manoeuvre within one. Without it, the models keep their configured frequencies. The mode chain switches from a
  model to each other one with probability \f$(1 - e^{-\lambda dt})/(M-1)\f$ (M counted without the rest model).

  Rest model (\e restModel, any IMM): \f$v_T = a_T = j_T = 0\f$, the position a random walk (\e sigmaDriftRest), so
  that a target at rest is averaged over seconds; it starts at probability 0 and is entered slowly (\e
  restEntryRate), because the motion of a far or slowly reversing target hides in the range noise and looks at rest.

  Other motion models, by \e motionModel: MOTION_SINGER_ACCELERATION, two Singer acceleration models sharing
  \f$\tau\f$ (quiet \e sigmaAccelerationQuiet, manoeuvring \e sigmaAcceleration; with \e interactingModels false,
  the single Singer filter of \e sigmaAcceleration); MOTION_SINGER_JERK, one more state per axis,
  \f$\dot a_T = j_T\f$, \f$\dot j_T = -j_T/\tau + w\f$ (density \f$2\sigma_j^2/\tau\f$, stationary std of the jerk
  \e sigmaJerk for the manoeuvring model, \e sigmaJerkQuiet for the quiet one), whose prediction carries the change
  of the acceleration; MOTION_MANOEUVRE_JERK, the quiet model on the acceleration and the manoeuvring one on the jerk.
  The state is [p, v_T, a_T, j_T] in every case (the acceleration models hold \f$j_T = 0\f$); getCovariance()
  returns the [p, v_T, a_T] block.

  Tuning: \e sigmaAccelerationQuiet trades the smoothness of the estimate of a slow target against its lag when it
  starts; \e sigmaJerkHarmonic how fast the harmonic model follows a change of the manoeuvre; \e restEntryRate and
  \e sigmaDriftRest how readily and how firmly a target is taken to be at rest. \e sigmaAcceleration (6 m/s^2, the
  manoeuvres of the S path and the gate) is the manoeuvring model of MOTION_SINGER_ACCELERATION only.

  Measurement noise: pixel noise \f$\sigma_{px}\f$ on u and v (\e pixelNoise) and a relative range noise
  \f$\sigma_r\f$ (\e rangeNoise), \f$r \leftarrow r (1 + \sigma_r \epsilon)\f$. Both must be > 0 so that the
  measurement covariance is positive definite at any range.

  \code
  vpTargetMotionEstimatorConfig cfg;   // 20 Hz; IMM of a quiet Singer model (2 m/s^2), one adaptive harmonic model
                                       // and the rest model; front camera
  cfg.pixelNoise = 1.7;                // the sensor's noise
  cfg.rangeNoise = 0.088;
  cfg.maxLatencySteps = 5;
  cfg.validate();                      // throws vpException (badValue) naming the first bad field
  vpTargetMotionEstimator estimator(cfg);
  \endcode

  A two-model Singer IMM instead (acceleration models only):
  \code
  cfg.motionModel = vpTargetMotionEstimatorConfig::MOTION_SINGER_ACCELERATION;
  cfg.sigmaAccelerationQuiet = 0.3;
  cfg.restModel = false;
  \endcode
*/
class VISPNMPC_EXPORT vpTargetMotionEstimatorConfig
{
public:
  //! Motion model of the target's acceleration.
  enum vpMotionModel
  {
    MOTION_SINGER_ACCELERATION, //!< both models Singer on the acceleration (sigmaAcceleration, sigmaAccelerationQuiet)
    MOTION_SINGER_JERK,         //!< both models Singer on the jerk (sigmaJerk, sigmaJerkQuiet)
    MOTION_MANOEUVRE_JERK,      //!< quiet model Singer on the acceleration, manoeuvring model Singer on the jerk
    MOTION_MANOEUVRE_HARMONIC   //!< quiet model Singer on the acceleration, one harmonic model per manoeuvreFrequencies
  };
  //! Most entries of manoeuvreFrequencies.
  static constexpr int kMaxManoeuvreFrequencies = 7;
  //! Most models of the IMM: the quiet one, the harmonic ones, the periodic one and the rest model.
  static constexpr int kMaxModels = 3 + kMaxManoeuvreFrequencies;

  double dt = 0.05; //!< Step of propagate() [s], > 0.
  //! Motion model (see the class description): the quiet Singer model and harmonic manoeuvre models.
  vpMotionModel motionModel = MOTION_MANOEUVRE_HARMONIC;
  //! Stationary std of the target jerk of the manoeuvring jerk model [m/s^3], >= 0.
  double sigmaJerk = 10.0;
  //! Stationary std of the target jerk of the quiet jerk model (MOTION_SINGER_JERK) [m/s^3], >= 0.
  double sigmaJerkQuiet = 3.0;
  /*!
    Angular frequencies \f$\omega\f$ of the harmonic manoeuvring models (MOTION_MANOEUVRE_HARMONIC) [rad/s]: 1 to
    kMaxManoeuvreFrequencies entries, each finite and in [0, 100] (exactly one without interactingModels; > 0 with
    adaptiveFrequency). Default one model at 1 rad/s (a period of 6.3 s), where adaptiveFrequency starts it; a fixed
    bank is typically an octave apart, e.g. 0.7 and 1.4 rad/s (doc/target_estimation.md, "Harmonic models").
  */
  std::vector<double> manoeuvreFrequencies = {1.0};
  /*!
    true (MOTION_MANOEUVRE_HARMONIC): the harmonic models follow the target's frequency, and the periodic model
    (sigmaJerkPeriodic) is added at it. The bank keeps its shape (each frequency relative to the geometric mean of
    manoeuvreFrequencies, which is where it starts) and is re-centred on the frequency of the sinusoid fitted to the
    measured target positions of the last frequencyWindow seconds, once the fit is accepted (minPeriodicFraction;
    doc/target_estimation.md, "Adaptive frequency").
  */
  bool adaptiveFrequency = true;
  //! Length of the window of measured target positions the frequency is fitted to [s], in (0, 600], at most 100000
  //! steps of dt. Default 8: more than one period of the slowest manoeuvre tracked (0.8 rad/s).
  double frequencyWindow = 8.0;
  //! The fitted frequency is used once the sinusoid explains at least this fraction of the variance of the window's
  //! positions about their linear drift, in [0, 1]: a target at rest or moving without a period is not given one.
  double minPeriodicFraction = 0.5;
  //! Jerk noise of the periodic model (adaptiveFrequency), as sigmaJerkHarmonic [m/s^3], >= 0. Default 0.1: a
  //! target that keeps its period and amplitude.
  double sigmaJerkPeriodic = 0.1;
  double minManoeuvreFrequency = 0.3; //!< Lower clamp of the bank's centre frequency [rad/s], > 0.
  double maxManoeuvreFrequency = 3.0; //!< Upper clamp of the bank's centre frequency [rad/s], >= minManoeuvreFrequency.
  //! Jerk noise of the harmonic models: white noise of density \f$2\sigma^2/\tau\f$ on \f$j_T\f$ [m/s^3], >= 0.
  double sigmaJerkHarmonic = 1.0;
  double initialJerkStd = 5.0; //!< Prior std of the target jerk at initialisation (jerk models) [m/s^3], >= 0.
  double tau = 1.0;            //!< Singer time constant of the target acceleration [s], > 0.
  //! Stationary std of the target acceleration of the manoeuvring model (the only model when interactingModels is
  //! false) of the acceleration models [m/s^2], >= 0. Default 6: the S path and gate manoeuvres (up to 7.4 m/s^2).
  double sigmaAcceleration = 6.0;
  //! Stationary std of the target acceleration of the quiet model [m/s^2], >= 0 (unused without interactingModels).
  //! Default 2: the drift of a hovering or slowly moving target; 0.3 suits a target that is either at rest or
  //! manoeuvring, without the rest model.
  double sigmaAccelerationQuiet = 2.0;
  /*!
    true (IMM only): one more model, the rest model, for a target that does not move: its velocity, acceleration and
    jerk are zero and its position (relative to the vehicle, once the vehicle's own motion is taken out) follows a
    random walk of density \f$\sigma_0^2\f$ (\f$\sigma_0\f$ = sigmaDriftRest). It is what lets the filter average a
    noisy range over seconds when the target is at rest, while the other models stay ready for its first move (the
    "move-stop-move" IMM of ground-target tracking).
  */
  bool restModel = true;
  //! Position random walk of the rest model [m/sqrt(s)], >= 0 (used with restModel).
  double sigmaDriftRest = 0.01;
  /*!
    Rate of the switch into the rest model [1/s], >= 0 (used with restModel): per step, each other model switches
    into it with probability 1 - exp(-restEntryRate dt); it switches out to each other model as they switch among
    themselves (modeSwitchRate). Slower than modeSwitchRate so that the moment of zero velocity at the reversal of
    an oscillating target, which looks like rest for a few steps, does not pull the prediction towards rest.
  */
  double restEntryRate = 1e-4;
  //! Rate of the Markov mode switching [1/s], >= 0: per step, a model switches to the other with probability
  //! 1 - exp(-modeSwitchRate dt) (0.5/s: mean dwell 2 s, 2.5 % per 50 ms step).
  double modeSwitchRate = 0.5;
  //! true: IMM of the quiet, manoeuvring (and rest) models; false: the single manoeuvring model (Singer with
  //! sigmaAcceleration, Singer jerk with sigmaJerk, or the harmonic model of the one manoeuvreFrequencies entry).
  bool interactingModels = true;
  double pixelNoise = 1.0;     //!< Pixel noise std per image axis [px], > 0.
  double rangeNoise = 0.03;    //!< Relative range noise std [-], > 0.
  double velocityNoise = 0.05; //!< Std of the vehicle-velocity input per axis [m/s], >= 0.
  //! Intrinsics (perspective, no distortion): px, py > 0 (px = py = 448.1, u0 = 376, v0 = 240 by default).
  vpCameraParameters cam{448.1, 448.1, 376.0, 240.0};
  vpColVector p_BC{0.1, 0.0, 0.0}; //!< Camera centre in the body frame [m] (3).
  //! Camera-to-body rotation (front looking: z_C = x_B, x_C = -y_B, y_C = -z_B).
  vpRotationMatrix R_BC{0, 0, 1, -1, 0, 0, 0, -1, 0};
  double initialVelocityStd = 3.0;         //!< Prior std of the target velocity at initialisation [m/s], >= 0.
  double initialAccelerationStd = 3.0;     //!< Prior std of the target acceleration at initialisation [m/s^2], >= 0.
  unsigned int maxLatencySteps = 20;       //!< Delayed measurements accepted up to this many steps old, <= 10000.
  double gateThreshold = 16.27;            //!< Chi-square (3 dof) gate on the NIS, > 0 (+inf disables the gate).
  unsigned int maxConsecutiveOutliers = 5; //!< After this many consecutive gated measurements, re-initialise.
  double maxPositionStd = 1.0;             //!< isTrustworthy() is false above this position std [m], > 0 ...
  //! ... unless it is within this fraction of the estimated range (>= 0): a far target seen with a relative range
  //! noise keeps a position std proportional to its range, yet its bearing and range are as useful (0.2 = 20 %).
  double maxRelativePositionStd = 0.2;

  /*!
    Checks every field.
    \exception vpException::badValue naming the first invalid field (non-finite, out of range, p_BC not a 3-vector,
    R_BC not a rotation, invalid intrinsics).
  */
  void validate() const;
};

#endif
