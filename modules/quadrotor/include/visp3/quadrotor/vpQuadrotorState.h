/*
 * Full truth state of the simulated quadrotor.
 */
#ifndef VP_QUADROTOR_STATE_H
#define VP_QUADROTOR_STATE_H

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpQuadrotorState
  \ingroup group_quadrotor
  \brief Truth state of the simulated quadrotor (frames of \ref design "doc/design.md": W z up, B x forward, y left,
  z up).

  Position \f$p_W\f$, velocity \f$v_W\f$, attitude \f$q_{WB}\f$ (Hamilton, maps body vectors into W), body rates
  \f$\omega_B\f$, and the actuator states: the actual mass-normalised collective thrust (after its lag) and the
  actual body torque (after the motor lag).

  \code
  vpQuadrotorState x = vpQuadrotorState::atRest(0, 0, 1, 0.0); // hovering at (0,0,1), yaw 0
  vpRotationMatrix wRb = x.wRb();
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorState
{
public:
  //! At rest at the origin, level, yaw 0, thrust state vpStandardGravity (hover), zero torque.
  vpQuadrotorState();

  /*!
    At rest, level, at (x, y, z) with the given yaw, thrust state at hover (\p gravity).
    \param x, y, z : position in W [m].
    \param yaw : heading about z_W [rad].
    \param gravity : hover thrust [m/s^2].
  */
  static vpQuadrotorState atRest(double x, double y, double z, double yaw, double gravity = vpStandardGravity);

  //! Rotation \f$R_{WB}\f$ from the quaternion.
  vpRotationMatrix wRb() const;
  //! Pose \f$^W M_B\f$.
  vpHomogeneousMatrix wMb() const;
  //! Roll, pitch, yaw (ZYX convention, \f$R_{WB} = R_z(\psi) R_y(\theta) R_x(\phi)\f$) [rad], 3-vector.
  vpColVector rollPitchYaw() const;

  vpColVector p_W;         //!< Position of the body origin in W [m] (3).
  vpColVector v_W;         //!< Velocity in W [m/s] (3).
  vpQuaternionVector q_WB; //!< Attitude, (x, y, z, w) storage, unit.
  vpColVector w_B;         //!< Body rates in B [rad/s] (3).
  double thrust;           //!< Actual mass-normalised collective thrust [m/s^2].
  vpColVector torque_B;    //!< Actual body torque [N m] (3).
};

#endif
