/*
 * Gains and limits of the classical quadrotor IBVS baseline.
 */
#ifndef VP_QUADROTOR_IBVS_GAINS_H
#define VP_QUADROTOR_IBVS_GAINS_H

#include <visp3/core/vpConfig.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpQuadrotorIbvsGains
  \ingroup group_quadrotor
  \brief Gains and limits of the classical IBVS cascade of vpQuadrotorIbvsController (defaults and their
  justification in doc/ibvs_baseline.md): the options of the IBVS baseline. In a vpQuadrotorScenario the limits
  maxRate, maxYawRate, maxThrust, the useTargetVelocity switch and gravity come from the scenario
  (vpQuadrotorScenario::ibvsGains()).

  \code
  vpQuadrotorIbvsGains g;
  g.maxSpeed = 5.0;
  vpQuadrotorIbvsController ibvs(bMc, 2.0, g);
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorIbvsGains
{
public:
  double lambdaZero = 4.0;            //!< Servo gain at zero error [1/s].
  double lambdaInfinity = 0.6;        //!< Servo gain at large error [1/s].
  double lambdaSlope = 5.0;           //!< Slope of the adaptive gain at zero error.
  double integralGain = 0.0;          //!< Task-space integral gain k_I [1/s^2] (0: pure proportional IBVS).
  double integralLimit = 2.0;         //!< Norm limit of the integrated task error [s].
  bool compensateTargetMotion = true; //!< Add the estimated error drift term -J^+ de/dt (textbook moving-target IBVS).
  double motionFilterTimeConstant = 0.3; //!< Low-pass time constant of the de/dt estimate [s].
  double maxSpeed = 6.0;                 //!< Velocity reference norm limit [m/s].
  double maxYawRate = 1.5;               //!< Yaw-rate reference limit [rad/s].
  double velocityGain = 4.0;             //!< K_v [1/s].
  double maxTilt = 0.4363323129985824;   //!< Tilt limit of the thrust direction [rad] (25 deg).
  double attitudeGain = 8.0;             //!< K_R [1/s].
  double maxRate = 3.0;                  //!< Roll/pitch-rate command limit [rad/s].
  double maxThrust = 20.0;               //!< Collective thrust command limit [m/s^2].
  double holdTimeout = 0.5;              //!< Hold the last reference this long without measurement [s].
  bool useTargetVelocity = false;        //!< Feed the target velocity forward when the observation knows it.
  double gravity = vpStandardGravity;    //!< Gravity [m/s^2].

  /*!
    Throws vpException::badValue naming the field and its allowed range: every gain and limit finite and > 0
    (maxTilt in (0, 80 deg]), integralGain, motionFilterTimeConstant and holdTimeout >= 0, all <= 1e6.
  */
  void validate() const;
};

#endif
