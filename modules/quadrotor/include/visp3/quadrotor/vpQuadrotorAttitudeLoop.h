/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpQuadrotorAttitudeLoop.h
  \brief The thrust and reduced-attitude loop of the cascaded baselines (IBVS, follow): a desired acceleration and
  yaw rate to the command [c, wx, wy, wz].
*/
#ifndef VP_QUADROTOR_ATTITUDE_LOOP_H
#define VP_QUADROTOR_ATTITUDE_LOOP_H

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/vispnmpc_config.h>

//! The limits and gain of vpQuadrotorAttitudeLoop().
struct VISPNMPC_EXPORT vpQuadrotorAttitudeLoopGains
{
  double gravity = vpStandardGravity; //!< Gravity [m/s^2].
  double maxTilt = 0.0;               //!< Tilt limit of the desired specific force [rad].
  double maxThrust = 0.0;             //!< Collective thrust command limit [m/s^2].
  double attitudeGain = 0.0;          //!< Reduced-attitude gain [1/s].
  double maxRateXY = 0.0;             //!< Roll and pitch rate limit [rad/s].
  double maxRateZ = 0.0;              //!< Yaw rate limit [rad/s].
};

/*!
  The command [c, wx, wy, wz] that realises the desired acceleration \e a_W (3, world frame) [m/s^2] and the yaw rate
  \e yawRate about z_W [rad/s] from the attitude \e wRb: the desired specific force \f$f = a_W + g e_z\f$ with
  \f$f_z \ge 0.3 g\f$ and its tilt limited to maxTilt; the collective thrust \f$c = f \cdot z_B\f$ clamped to
  [0, maxThrust]; the body rates \f$\omega_B = K_R R^\top \theta(z_B \to f/\|f\|) + \dot\psi R^\top e_z\f$ (rotate z_B
  onto the force direction), roll and pitch rates clamped to maxRateXY, the yaw rate to maxRateZ.
*/
VISPNMPC_EXPORT vpColVector vpQuadrotorAttitudeLoop(const vpRotationMatrix &wRb, const vpColVector &a_W, double yawRate,
                                                    const vpQuadrotorAttitudeLoopGains &gains);

#endif
