/*
 * Physical and low-level control parameters of the simulated quadrotor (truth model).
 */
#ifndef VP_QUADROTOR_PARAMETERS_H
#define VP_QUADROTOR_PARAMETERS_H

#include <visp3/core/vpColVector.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpQuadrotorParameters
  \ingroup group_quadrotor
  \brief Physical values of the simulated quadrotor (an AscTec-Hummingbird-like vehicle) and of its on-board
  body-rate controller.

  The defaults are the values used by every scenario (doc/simulator.md explains where they come from):
  - mass \f$m = 0.68\f$ kg, inertia \f$J = \mathrm{diag}(0.007, 0.007, 0.012)\f$ kg m\f$^2\f$;
  - collective thrust, mass-normalised, \f$c \in [0, 25]\f$ m/s\f$^2\f$ (about 2.5 g), first-order lag
    \f$\tau_c = 0.03\f$ s;
  - body-rate commands saturated at 10 rad/s (roll, pitch) and 4 rad/s (yaw);
  - body-rate PID at 1000 Hz producing a torque \f$\tau = J(K_p e + K_i \int e + K_d \dot e) + \omega \times J\omega\f$,
    saturated at (1.0, 1.0, 0.2) N m and passed through a first-order motor lag \f$\tau_m = 0.02\f$ s;
  - linear drag \f$a_{drag} = -R\,D\,R^\top v\f$ with \f$D = \mathrm{diag}(0.10, 0.10, 0.05)\f$ 1/s.

  \code
  vpQuadrotorParameters p;      // documented defaults
  p.dragCoefficients = 0.0;     // no drag
  p.validate();                 // throws vpException on an invalid value
  vpQuadrotorSimulator sim(p);
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorParameters
{
public:
  //! Builds the documented default values.
  vpQuadrotorParameters();

  /*!
    Checks every value (finite, positive where needed, consistent limits).
    \exception vpException::badValue on the first invalid value, naming it.
  */
  void validate() const;

  double mass;                  //!< Vehicle mass [kg] (0.68).
  vpColVector inertia;          //!< Principal moments of inertia (Jxx, Jyy, Jzz) [kg m^2] (0.007, 0.007, 0.012).
  double gravity;               //!< Gravity magnitude [m/s^2] (vpStandardGravity), acting along -z_W.
  double thrustMin;             //!< Minimum mass-normalised collective thrust [m/s^2] (0).
  double thrustMax;             //!< Maximum mass-normalised collective thrust [m/s^2] (25).
  double thrustTimeConstant;    //!< First-order lag of the collective thrust [s] (0.03).
  vpColVector rateMax;          //!< Saturation of the body-rate command (x, y, z) [rad/s] (10, 10, 4).
  vpColVector torqueMax;        //!< Saturation of the body torque (x, y, z) [N m] (1.0, 1.0, 0.2).
  double torqueTimeConstant;    //!< First-order motor lag on the body torque [s] (0.02).
  vpColVector rateKp;           //!< Body-rate PID proportional gains [1/s] (20, 20, 10).
  vpColVector rateKi;           //!< Body-rate PID integral gains [1/s^2] (0, 0, 0: see doc/simulator.md).
  vpColVector rateKd;           //!< Body-rate PID derivative gains [-] (0, 0, 0).
  vpColVector dragCoefficients; //!< Linear drag, body axes (x, y, z) [1/s] (0.10, 0.10, 0.05).
  double innerRate;             //!< Inner integration and body-rate PID rate [Hz] (1000, must be >= 500).
  //! Actuator gain mismatch for robustness studies: the collective thrust command is multiplied by it before the
  //! saturation (1: the vehicle produces what is commanded).
  double thrustGain;
};

#endif
