/*
 * Truth model of a quadrotor flying on collective thrust and body-rate commands.
 */
#ifndef VP_QUADROTOR_SIMULATOR_H
#define VP_QUADROTOR_SIMULATOR_H

#include <array>

#include <visp3/core/vpColVector.h>
#include <visp3/quadrotor/vpQuadrotorParameters.h>
#include <visp3/quadrotor/vpQuadrotorState.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpQuadrotorSimulator
  \ingroup group_quadrotor
  \brief Rigid-body quadrotor truth model: collective thrust and body-rate commands tracked by an on-board body-rate
  PID, with actuator lags, saturations and linear drag.

  The model is deliberately richer than the NMPC's prediction model (\ref design "doc/design.md"), so that a comparison
  is honest. At each inner step \f$h = 1/f_{inner}\f$ (1 kHz by default): \f[ \begin{aligned} e &=
  \mathrm{sat}(\omega_{cmd}) - \omega_B, \quad
   \tau_{des} = \mathrm{sat}\big(J (K_p e + K_i {\textstyle\int} e + K_d \dot e) + \omega_B \times J \omega_B\big),\\
   \dot\tau &= (\tau_{des} - \tau)/\tau_m, \qquad \dot c = (\mathrm{sat}(c_{cmd}) - c)/\tau_c,\\
   J \dot\omega_B &= \tau - \omega_B \times J \omega_B, \qquad
   \dot v_W = R_{WB} (0, 0, c)^\top + g_W - R_{WB} D R_{WB}^\top v_W, \qquad \dot p_W = v_W,
  \end{aligned}
  \f]
  The lags are integrated exactly over \f$h\f$; \f$\omega_B\f$ and \f$v_W\f$ by semi-implicit Euler, the position
  by the trapezoidal rule, and the attitude on SO(3) with the exponential map,
  \f$q_{WB} \leftarrow q_{WB} \otimes \mathrm{Exp}(\omega_B h)\f$ (body rates multiply on the right), so that a
  constant rate gives exactly \f$R(t) = R(0)\,\mathrm{Exp}(\omega t)\f$. No Euler angles are integrated.

  \code
  vpQuadrotorSimulator sim;                                   // default vpQuadrotorParameters
  sim.setState(vpQuadrotorState::atRest(0, 0, 1, 0));
  vpColVector u(4, 0.0);
  u[0] = vpStandardGravity;                                   // hover thrust, zero body rates
  for (int k = 0; k < 100; ++k)
    sim.step(u, 0.05);                                        // 5 s at 20 Hz, 50 inner steps each
  std::cout << sim.getState().p_W.t() << std::endl;
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorSimulator
{
public:
  /*!
    \param params : physical parameters, validated.
    \exception vpException::badValue if a parameter is invalid.
  */
  explicit vpQuadrotorSimulator(const vpQuadrotorParameters &params = vpQuadrotorParameters());

  /*!
    Sets the full state (and resets the PID memory and the time to 0).
    \exception vpException::badValue on a non-finite value or a zero quaternion; the simulator keeps its state.
  */
  void setState(const vpQuadrotorState &state);

  //! Current truth state.
  vpQuadrotorState getState() const;

  /*!
    Holds the command \p u = [c, wx, wy, wz] (mass-normalised thrust [m/s^2], body rates [rad/s]) for \p dt
    seconds: ceil(dt * innerRate) equal inner steps.
    \exception vpException::badValue on a non-finite command or dt <= 0 (the state is left unchanged);
    vpException::dimensionError if u does not have 4 elements.
  */
  void step(const vpColVector &u, double dt);

  //! Simulated time since the last setState() [s].
  double getTime() const { return m_time; }

  //! Parameters in use.
  const vpQuadrotorParameters &getParameters() const { return m_params; }

private:
  void innerStep(const double cmd[4], double h);

  vpQuadrotorParameters m_params;
  // Internal state as plain arrays (Eigen is a private dependency of the module).
  std::array<double, 3> m_p;
  std::array<double, 3> m_v;
  std::array<double, 4> m_q; // x, y, z, w
  std::array<double, 3> m_w;
  std::array<double, 3> m_tau;
  double m_c;
  std::array<double, 3> m_rateIntegral;
  std::array<double, 3> m_prevRateError;
  double m_time;
};

#endif
