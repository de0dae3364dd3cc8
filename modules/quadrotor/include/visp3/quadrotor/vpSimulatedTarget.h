/*
 * Point targets of the scenarios, as closed-form functions of time.
 */
#ifndef VP_SIMULATED_TARGET_H
#define VP_SIMULATED_TARGET_H

#include <visp3/core/vpColVector.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpSimulatedTarget
  \ingroup group_quadrotor
  \brief Point target moving as a closed-form function of time (doc/simulator.md): position and velocity.

  With \f$\sigma(t)\f$ the smoothstep ramp over \f$[0, T_r]\f$ (\f$\sigma = 3s^2 - 2s^3,\ s = t/T_r\f$, then 1):
  - stationary: \f$p_T(t) = p_0\f$;
  - S path: \f$x_T = x_0 + V \int_0^t \sigma\f$, \f$y_T = y_0 + A\,\sigma(t) \sin(2\pi t/T)\f$, \f$z_T = z_0\f$
    (defaults V = 3.6 m/s, A = 3 m, T = 4 s, \f$T_r\f$ = 1 s: peak speed about 6 m/s);
  - gate: \f$p_T = p_0 + A\,\sigma(t) \sin(\Omega t)\,(\cos\psi, \sin\psi, 0)\f$ with
    \f$\Omega = V_{peak} / A\f$ (A = 1.5 m, \f$V_{peak}\f$ = 2 m/s), a back-and-forth motion along the horizontal
    heading \f$\psi\f$ (default 0: along x, towards and away from a camera looking along x).
  The velocity is the exact time derivative of the position.

  \code
  vpColVector p0(3); p0[0] = 3; p0[2] = 1;
  vpSimulatedTarget target = vpSimulatedTarget::sPath(p0, 3.6);
  vpColVector p = target.position(2.0), v = target.velocity(2.0);
  \endcode
*/
class VISPNMPC_EXPORT vpSimulatedTarget
{
public:
  //! Kind of motion.
  enum Motion
  {
    STATIONARY,
    S_PATH,
    GATE
  };

  //! A stationary target at the origin.
  vpSimulatedTarget();

  //! Stationary target at \p p0 (3). \exception vpException::badValue if not a finite 3-vector.
  static vpSimulatedTarget stationary(const vpColVector &p0);
  /*!
    S path starting at \p p0, forward speed \p speed [m/s], lateral amplitude [m], period [s], ramp time [s].
    \exception vpException::badValue on a non-finite value, period <= 0 or ramp < 0.
  */
  static vpSimulatedTarget sPath(const vpColVector &p0, double speed = 3.6, double amplitude = 3.0, double period = 4.0,
                                 double rampTime = 1.0);
  /*!
    Oscillation about \p p0 along the horizontal heading \p headingRad (0: along x) with \p amplitude [m] and peak
    speed \p peakSpeed [m/s], ramped in over \p rampTime. \exception vpException::badValue on amplitude <= 0 or
    invalid values.
  */
  static vpSimulatedTarget gate(const vpColVector &p0, double amplitude = 1.5, double peakSpeed = 2.0,
                                double rampTime = 1.0, double headingRad = 0.0);

  //! Position in W at time \p t [m] (3).
  vpColVector position(double t) const;
  //! Velocity in W at time \p t [m/s] (3).
  vpColVector velocity(double t) const;
  //! Motion kind.
  Motion getMotion() const { return m_motion; }

private:
  //! The target of stationary(p0) with the motion \e motion and its parameters (checked by the caller).
  static vpSimulatedTarget moving(const vpColVector &p0, Motion motion, double speed, double amplitude, double period,
                                  double rampTime);

  Motion m_motion;
  double m_p0[3];
  double m_speed;
  double m_amplitude;
  double m_period;
  double m_ramp;
  double m_heading[2]; // unit horizontal direction of the gate motion
};

#endif
