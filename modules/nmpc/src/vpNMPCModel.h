/*
 * Internal (not installed): the discrete quadrotor + spherical-feature model used by vpServoNMPC, with analytic
 * Jacobians. Plain Eigen, no ViSP, no Ceres.
 */
#ifndef VP_NMPC_MODEL_INTERNAL_H
#define VP_NMPC_MODEL_INTERNAL_H

#include <visp3/vispnmpc_config.h>

#include <Eigen/Dense>

namespace vpNMPCInternal {
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat94 = Eigen::Matrix<double, 9, 4>;

//! [v]x
Mat3 skew(const Vec3 &v);
//! SO(3) exponential (Rodrigues, series near 0).
Mat3 expSO3(const Vec3 &phi);
//! Right Jacobian of SO(3): Exp(phi + d) ~ Exp(phi) Exp(Jr(phi) d).
Mat3 rightJacobianSO3(const Vec3 &phi);
//! SO(3) logarithm, angle in [0, pi].
Vec3 logSO3(const Mat3 &R);
//! Inverse of the right Jacobian: Log(Exp(phi) Exp(d)) ~ phi + Jr^-1(phi) d (|phi| < pi).
Mat3 rightJacobianInvSO3(const Vec3 &phi);

/*!
  Model state at one stage. The feature (bearing n and range r in the camera) is carried through the quantity the
  objective uses anyway, rho_W = R_WB (R_BC n r + p_BC), the target position relative to the body origin in
  world-aligned axes (the paper's attitude-compensated relative position). Given the attitude, (n, r) <-> rho_W is a
  bijection, and doc/sphere_so3.md's feature/range kinematics with the camera twist of doc/design.md are exactly
  rho_dot = v_T - v_W, which integrates without discretisation error; n, r are recovered by featureOf().
*/
struct State
{
  Vec3 v = Vec3::Zero();     //!< v_W
  Mat3 R = Mat3::Identity(); //!< R_WB
  Vec3 rho = Vec3::Zero();   //!< target minus body origin, world axes
};

//! x [+] d with d in the error-state coordinates below: (v + dv, R Exp(dtheta), rho + drho).
State boxplus(const State &x, const Eigen::Matrix<double, 9, 1> &d);
//! x [-] y = (v_x - v_y, Log(R_y^T R_x), rho_x - rho_y), so that y [+] (x [-] y) = x.
Eigen::Matrix<double, 9, 1> boxminus(const State &x, const State &y);

//! Error-state coordinates used by the Jacobians: [dv (3), dtheta (3, right perturbation R Exp(dtheta)), drho (3)].
struct StepJacobian
{
  Mat9 A;  //!< d x_{k+1} / d x_k
  Mat94 B; //!< d x_{k+1} / d u_k, u = [c, wx, wy, wz]
};

struct ModelParams
{
  double dt = 0.05;
  Vec3 g = Vec3(0, 0, -vpStandardGravity);
  Vec3 vT = Vec3::Zero();   //!< constant target velocity (world) of step() without a per-step target displacement
  Vec3 drag = Vec3::Zero(); //!< linear drag, body axes (1/s): a_drag = -R D R^T v
  Vec3 p_BC = Vec3(0.1, 0, 0);
  Mat3 R_BC = (Mat3() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
};

/*!
  One control step with u = [c, w] held constant over dt: R+ = R Exp(w dt) exactly; velocity and relative position
  integrate the thrust direction R Exp(w tau) e_z with Simpson's rule (4th order):
  v+ = v + dt g + c R Iv,  rho+ = rho + dpT - dt v - dt^2/2 g - c R Ip,
  Iv = dt/6 (e_z + 4 E(dt/2) + E(dt)),  Ip = dt^2/6 (e_z + 2 E(dt/2)),  E(tau) = Exp(w tau) e_z.
  Optional linear drag a_d = -R D R^T v (D = diag(drag)) is added with the start-of-step value (explicit, D dt << 1):
  v+ += dt a_d, rho+ -= dt^2/2 a_d.
  dpT is the target's own displacement over the step (world): exact for any target motion, since the relative
  position integrates rho_dot = v_T - v_W. The Jacobians do not depend on it.
*/
void step(const ModelParams &p, const State &x, const Vec4 &u, const Vec3 &dpT, State &xn, StepJacobian *J = nullptr);
//! step() for a target moving with the constant velocity p.vT (dpT = dt p.vT).
void step(const ModelParams &p, const State &x, const Vec4 &u, State &xn, StepJacobian *J = nullptr);

//! Camera-frame target point p_C = R_BC^T (R^T rho - p_BC), bearing n = p_C/|p_C|, range r = |p_C|.
void featureOf(const ModelParams &p, const State &x, Vec3 &n, double &r);

//! Inverse of featureOf(): rho = R (R_BC n r + p_BC).
State stateFromMeasurement(const ModelParams &p, const Vec3 &n, double r, const Vec3 &v_W, const Mat3 &R_WB);

} // namespace vpNMPCInternal
#endif
