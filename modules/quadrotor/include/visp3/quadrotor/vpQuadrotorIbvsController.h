/*
 * Classical IBVS baseline on the quadrotor: vpServo on an image point and a depth feature, cascaded with a
 * velocity and attitude controller.
 */
#ifndef VP_QUADROTOR_IBVS_CONTROLLER_H
#define VP_QUADROTOR_IBVS_CONTROLLER_H

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/quadrotor/vpQuadrotorController.h>
#include <visp3/quadrotor/vpQuadrotorIbvsGains.h>
#include <visp3/vispnmpc_config.h>
#include <visp3/visual_features/vpFeatureDepth.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

/*!
  \class vpQuadrotorIbvsController
  \ingroup group_quadrotor
  \brief The classical image-based visual servo a ViSP user writes today for a quadrotor (as in ViSP's Bebop2 and
  Pixhawk examples), used as the baseline the NMPC must beat.

  Cascade, at each control step:
  1. Virtual camera V: the measured bearing is de-rotated with the measured roll and pitch,
     \f$n_V = R_{WV}^\top R_{WB} R_{BC}\, n_C\f$, \f$R_{WV} = R_z(\psi) R_{BC}^0\f$ (a level, yaw-only camera),
     so that tilting to accelerate does not read as an image error.
  2. Features in V: a vpFeaturePoint \f$(x, y) = (n_x/n_z, n_y/n_z)\f$ at depth \f$Z = r n_z\f$ with desired
     (0, 0, r*), and a vpFeatureDepth \f$\log(Z / Z^*)\f$ with \f$Z^* = r^*\f$.
  3. vpServo, EYEINHAND_L_cVe_eJe, current interaction matrix, adaptive gain
     \f$\lambda(\|e\|)\f$: controls the 4 DOF \f$\dot q = (v_x, v_y, v_z, \omega_z)\f$ of the yaw-only body frame
     through \f$^V V_H\f$ and a 6x4 \f$^H J_H\f$, optionally with a task-space integral term
     \f$-k_I J^+ \int e\,dt\f$ (PI-IBVS, anti-windup: frozen while the speed saturates, norm-clamped); speed saturated
  to \c maxSpeed, yaw rate to \c maxYawRate.
  4. Velocity loop: \f$a = K_v (v_{ref} - v_W)\f$ (+ target velocity feed-forward only if enabled and known),
     \f$f = a - g_W\f$ with its tilt limited to \c maxTilt; thrust \f$c = f \cdot z_B\f$, desired axis
     \f$z_d = f / \|f\|\f$.
  5. Attitude loop: \f$\omega_B = K_R\, R_{WB}^\top \theta(z_B \to z_d) + \dot\psi_{ref} R_{WB}^\top e_z\f$, rates
     clamped.
  On a missing measurement the last velocity reference is held for \c holdTimeout, then the vehicle brakes to
  hover. The gains and why they were chosen are in doc/ibvs_baseline.md.

  \code
  vpQuadrotorIbvsGains gains;      // documented defaults
  vpQuadrotorIbvsController ibvs(camera.get_bMc(), 2.0, gains);
  vpColVector u = ibvs.computeCommand(obs, t); // [c, wx, wy, wz]
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorIbvsController : public vpQuadrotorController
{
public:
  /*!
    \param bMc : camera pose in the body frame.
    \param rStar : desired camera-to-target range r* [m], > 0.
    \param gains : gains and limits.
    \exception vpException::badValue on r* <= 0 or an invalid gain.
  */
  vpQuadrotorIbvsController(const vpHomogeneousMatrix &bMc, double rStar,
                            const vpQuadrotorIbvsGains &gains = vpQuadrotorIbvsGains());
  ~vpQuadrotorIbvsController() override;
  // vpServo keeps raw pointers to the member features: no copies.
  vpQuadrotorIbvsController(const vpQuadrotorIbvsController &) = delete;
  vpQuadrotorIbvsController &operator=(const vpQuadrotorIbvsController &) = delete;

  /*!
    [c, wx, wy, wz] for the next control period.
    \exception vpException::badValue on a non-finite observation (the controller keeps its state).
  */
  vpColVector computeCommand(const vpQuadrotorObservation &obs, double t) override;
  //! True when the last command came from a fresh, usable measurement.
  bool lastSolveOk() const override { return m_lastOk; }
  //! "ibvs".
  std::string name() const override { return "ibvs"; }
  //! Clears the held reference.
  void reset() override;

  //! Last velocity reference in W [m/s] (3).
  vpColVector getVelocityReference() const { return m_vRef_W; }
  //! Last yaw-rate reference [rad/s].
  double getYawRateReference() const { return m_yawRateRef; }
  //! Gains in use.
  const vpQuadrotorIbvsGains &getGains() const { return m_gains; }

private:
  vpQuadrotorIbvsGains m_gains;
  double m_rStar;
  vpRotationMatrix m_bRc;
  vpServo m_task;
  vpFeaturePoint m_s, m_sStar;
  vpFeatureDepth m_sZ, m_sZStar;
  vpColVector m_vRef_W;
  double m_yawRateRef;
  double m_lastMeasurementTime;
  bool m_hasMeasurement;
  bool m_lastOk;
  bool m_speedSaturated;
  vpColVector m_errorIntegral;
  vpColVector m_errorDrift;
  vpColVector m_prevError;
  double m_prevYaw;
  double m_prevErrorTime;
  bool m_hasPrevError;
};

#endif
