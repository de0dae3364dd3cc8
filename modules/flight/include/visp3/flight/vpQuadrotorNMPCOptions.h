/*
 * ViSP-NMPC: typed options of the NMPC adapter and of its target-motion estimator. GPL-2.0-or-later.
 */
#ifndef VP_QUADROTOR_NMPC_OPTIONS_H
#define VP_QUADROTOR_NMPC_OPTIONS_H

#include <optional>

#include <visp3/estimation/vpTargetMotionEstimatorConfig.h>
#include <visp3/nmpc/vpServoNMPCConfig.h>
#include <visp3/vispnmpc_config.h>

/*!
  \struct vpQuadrotorNMPCOptions
  \ingroup group_flight
  \brief What vpQuadrotorNMPCController adds to a vpQuadrotorScenario to configure vpServoNMPC
  (vpQuadrotorNMPCController::makeConfig()) and its target-motion model. The name in parentheses after each field
  is its scenario parameter (doc/simulator.md, the runner's <tt>--set name=value</tt>).

  \code
  vpQuadrotorNMPCOptions o;
  o.constraint = vpServoNMPCConfig::CONSTRAINT_DISTANCE;
  o.rMin = 1.5;
  vpQuadrotorNMPCController nmpc(vpQuadrotorScenario("gate"), o);
  \endcode
*/
struct VISPNMPC_EXPORT vpQuadrotorNMPCOptions
{
  //! How the adapter estimates the target's motion (nmpc_target_model).
  enum vpTargetModel
  {
    TARGET_MODEL_ESTIMATOR, //!< vpTargetMotionEstimator (estimator, default)
    TARGET_MODEL_LOWPASS    //!< low-passed finite difference of the relative position (lowpass)
  };
  double tcMin = 2.0;              //!< Minimum time to collision [s], > 0 (tc_min).
  unsigned int horizon = 20;       //!< Horizon N [steps], in [1, 500] (nmpc_horizon).
  bool motionCompensation = true;  //!< Estimate and predict the target's motion (nmpc_motion_comp = 1).
  unsigned int maxIterations = 10; //!< Solver iteration cap per solve, in [1, 1000] (nmpc_max_iterations).
  //! Weight of the visibility term, >= 0 (nmpc_visibility_weight); unset: vpServoNMPCConfig's default.
  std::optional<double> visibilityWeight;
  //! Actuation delay [s], in [0, 1] (nmpc_actuation_delay); unset: min(dt, 1 / K_p) of the vehicle's body-rate loop.
  std::optional<double> actuationDelay;
  //! Time constant of the offset-free disturbance estimate [s], in [0, 100], 0 = off (nmpc_disturbance_tau; see
  //! vpServoNMPCConfig::disturbanceTimeConstant).
  double disturbanceTimeConstant = 1.0;
  double rMin = 1.0; //!< Safety distance of CONSTRAINT_DISTANCE [m], >= 0 and below r* (r_min).
  vpServoNMPCConfig::vpConstraintType constraint = vpServoNMPCConfig::CONSTRAINT_TTC;    //!< (constraint)
  vpServoNMPCConfig::vpVisibilityType visibility = vpServoNMPCConfig::VISIBILITY_ACTUAL; //!< (visibility)
  vpServoNMPCConfig::vpShootingType shooting = vpServoNMPCConfig::SHOOTING_SINGLE;       //!< (nmpc_shooting)
  vpServoNMPCConfig::vpSolverType solver = vpServoNMPCConfig::SOLVER_CERES;              //!< (nmpc_solver)
  vpTargetModel targetModel = TARGET_MODEL_ESTIMATOR;                                    //!< (nmpc_target_model)

  /*!
    Throws vpException::badValue naming the field and its allowed range. \e rStar > 0 (the scenario's r*) is the
    bound of rMin under CONSTRAINT_DISTANCE; 0 skips that check.
  */
  void validate(double rStar = 0.0) const;
};

/*!
  \struct vpQuadrotorTargetEstimatorOptions
  \ingroup group_flight
  \brief Motion model of the NMPC adapter's vpTargetMotionEstimator (vpQuadrotorNMPCController::makeEstimatorConfig();
  the measurement noise and camera come from the scenario). Parameter names in parentheses.
*/
struct VISPNMPC_EXPORT vpQuadrotorTargetEstimatorOptions
{
  double tau = 1.0;                    //!< Singer time constant [s], in (0, 100] (est_tau).
  double sigmaAcceleration = 6.0;      //!< Manoeuvre-model std, in (0, 100] (est_sigma_a).
  double sigmaAccelerationQuiet = 2.0; //!< Quiet-model acceleration std [m/s^2], in [0, 100] (est_sigma_a_quiet).
  //! Manoeuvring models (est_model): MOTION_MANOEUVRE_HARMONIC or MOTION_MANOEUVRE_JERK.
  vpTargetMotionEstimatorConfig::vpMotionModel motionModel = vpTargetMotionEstimatorConfig::MOTION_MANOEUVRE_HARMONIC;
  double sigmaJerkHarmonic = 1.0; //!< Harmonic models' jerk noise [m/s^3], in [0, 100] (est_sigma_jh).
  //! One harmonic model that follows the target's frequency, from 1 rad/s, instead of the fixed bank at 0.7 and 1.4
  //! rad/s (est_adaptive; MOTION_MANOEUVRE_HARMONIC only).
  bool adaptiveFrequency = true;
  double frequencyTimeConstant = 4.0; //!< Averaging time of the frequency estimate [s], in (0, 100] (est_freq_tau).
  //! The horizon takes the estimator's prediction of the target once its velocity std is at most this [m/s], and
  //! plans for a target at rest before (the first second after the first measurement, long outages), in (0, 100]
  //! (est_max_vstd).
  double maxPredictionVelocityStd = 1.0;
  bool restModel = true;             //!< Adds the rest model to the IMM (est_rest).
  double sigmaDriftRest = 0.01;      //!< Rest-model position random walk [m/sqrt(s)], in [0, 100] (est_sigma_rest).
  double restEntryRate = 1e-4;       //!< Rate of the switch into the rest model [1/s], in [0, 100] (est_rest_entry).

  //! Throws vpException::badValue naming the field and its allowed range.
  void validate() const;
};

#endif
