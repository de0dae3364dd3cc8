/*
 * vpServoNMPCCamera: model predictive spherical IBVS of a velocity-controlled 6-DOF camera (eye-in-hand).
 * GPL-2.0-or-later.
 */
#ifndef VP_SERVO_NMPC_CAMERA_H
#define VP_SERVO_NMPC_CAMERA_H

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/nmpc/vpServoNMPCCameraConfig.h>
#include <visp3/nmpc/vpServoNMPCSummary.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/vispnmpc_config.h>

#include <memory>

/*!
  \class vpServoNMPCCamera
  \ingroup group_nmpc
  \brief Nonlinear model predictive image-based visual servoing of a camera controlled in velocity (the model of
  vpSimulatorCamera and of a robot arm's eye-in-hand camera), on spherical point features vpFeatureSphereSO3 with
  their ranges; each control period one nonlinear least-squares problem over the horizon.

  Used like vpServo in eye-in-hand mode: add the features (current, desired) once, update the current ones each
  iteration, call computeControlLaw() and send the returned twist to the robot in the camera frame.

  <b>Model</b> (\ref nmpc_camera "doc/nmpc_camera.md"). The input is the camera twist
  \f$ \mathbf{v}_c = (\mathbf{v}, \boldsymbol{\omega}) \f$ in the camera frame, held over each step of
  \f$ \Delta t \f$, so the camera moves by the SE(3) exponential
  \f[ {}^{c_k}\mathbf{M}_{c_{k+1}} = \mathrm{Exp}(\mathbf{v}_{c,k}\,\Delta t) \f]
  (exactly what vpSimulatorCamera::setVelocity(vpRobot::CAMERA_FRAME, v) applies) and a static point seen at
  \f$ \mathbf{p}_{i,k} \f$ is seen at \f$ \mathbf{p}_{i,k+1} = \mathrm{Exp}(\mathbf{v}_{c,k}\Delta t)^{-1}
  \mathbf{p}_{i,k} \f$. The measured features give \f$ \mathbf{p}_{i,0} = r_i\,\mathbf{n}_i \f$ (bearing and range
  of each vpFeatureSphereSO3); \f$ r_k = \|\mathbf{p}\| \f$, \f$ \mathbf{n} = \mathbf{p}/r \f$.

  <b>Optimal control problem</b>, single shooting over the 6N twists, with the hard per-axis bounds
  \f$ |v_{c,j}| \le \f$ twistMax[j] (box constraints of the solver):
  \f[
  \min \sum_{k=1}^{N} \Big( \tau_k \sum_i \big( w_t \|\mathbf{n}_{i,k} \boxminus \mathbf{n}^*_i\|^2
   + w_r (r_{i,k} - r^*_i)^2 \big) + \sum_i \big( w_I \psi_I(\mathbf{n}_{i,k}) + w_d\,\psi(r_{min} - r_{i,k})^2 \big)
   + \|\mathbf{v}_{c,k-1}\|^2_{W_u} + \|\mathbf{v}_{c,k-1} - \mathbf{v}_{c,k-2}\|^2_{W_\Delta} \Big)
  \f]
  with \f$ \tau_k \f$ = terminalWeight at \f$ k = N \f$ (else 1), \f$ \mathbf{v}_{c,-1} \f$ the twist returned by the
  previous call, \f$ \mathbf{n} \boxminus \mathbf{n}^* = \mathbf{N}(\mathbf{q}^*)^\top
  \boldsymbol{\theta}(\mathbf{n}^*\rightarrow\mathbf{n}) \f$ the tangent error (its norm is the angle between the
  bearings, i.e. the norm of the error vpFeatureSphereSO3::error() gives the classical task), the image bound in the
  actual image plane written without division,
  \f$ \psi_I = (\psi(x_{min} n_z - n_x) + \psi(n_x - x_{max} n_z))^2 \f$ plus the same in y, with
  \f$ x_{min} = (u_{min} - u_0)/p_x \f$, ... (violated whenever \f$ n_z \le 0 \f$), and \f$ \psi \f$ the C1 hinge
  centred on the bound (zero further than the smoothing width inside, linear beyond it outside).
  Levenberg-Marquardt (the iteration of Ceres' trust-region minimizer: Jacobi scaling, projected line search on the
  bounds) with analytic sensitivities and a stage-wise Riccati solve of each damped Gauss-Newton step (O(N), no heap
  allocation), warm-started by the shifted previous plan, with an iteration cap (vpServoNMPCCameraConfig::maxIterations,
  default 3) and a wall-time cap (maxSolveTime, default 20 ms, far above the 0.5 ms the longest solves take).

  <b>Errors</b>: a bad configuration or input (no feature, a feature with a non-finite bearing or a range outside
  [1e-6, 1e6] m, an empty image bound, a non-positive bound, ...) throws vpServoException and leaves the task
  unchanged. A failed or non-finite solve falls back to the shifted previous plan (STATUS_FALLBACK), and to a zero
  twist if that is not finite either: the returned twist is always finite and within the bounds.

  \code
  vpServoNMPCCamera task;                        // N = 10, dt = 0.04 s
  task.setCameraParameters(cam);
  task.setImageBound(10, 630, 10, 470);          // pixels
  task.setVelocityLimits(0.5, 1.0);              // m/s, rad/s per axis
  vpFeatureSphereSO3 s[4], s_star[4];
  for (int i = 0; i < 4; ++i) {
    s_star[i].buildFrom(P_star[i]);              // desired point (vpPoint with its camera-frame coordinates)
    task.addFeature(s[i], s_star[i]);
  }
  while (!done) {
    for (int i = 0; i < 4; ++i) { P[i].track(cMo); s[i].buildFrom(P[i]); }
    vpColVector v_c = task.computeControlLaw();  // (v, w), camera frame
    robot.setVelocity(vpRobot::CAMERA_FRAME, v_c);
    done = task.getError().frobeniusNorm() < 1e-4;
  }
  \endcode
*/
class VISPNMPC_EXPORT vpServoNMPCCamera
{
public:
  //! Task with the default vpServoNMPCCameraConfig.
  vpServoNMPCCamera();
  //! Task with \e cfg; throws vpServoException if \e cfg is invalid.
  explicit vpServoNMPCCamera(const vpServoNMPCCameraConfig &cfg);
  ~vpServoNMPCCamera();
  //! Move (the task owns its solver workspace; copying is disabled).
  vpServoNMPCCamera(vpServoNMPCCamera &&) noexcept;
  //! Move assignment.
  vpServoNMPCCamera &operator=(vpServoNMPCCamera &&) noexcept;
  vpServoNMPCCamera(const vpServoNMPCCamera &) = delete;
  vpServoNMPCCamera &operator=(const vpServoNMPCCamera &) = delete;

  //! Replace the whole configuration (validated first). A new horizon length resets the plan.
  void setConfig(const vpServoNMPCCameraConfig &cfg);
  //! Current configuration.
  const vpServoNMPCCameraConfig &getConfig() const;

  /*!
    Add a point: current feature \e s (updated by the caller before each computeControlLaw(), as with vpServo) and
    desired feature \e s_star (its bearing and range are read at each call too). The task keeps references: both
    must outlive it or clearFeatures(). A new number of features resets the plan.
  */
  void addFeature(vpFeatureSphereSO3 &s, vpFeatureSphereSO3 &s_star);
  //! Number of features added.
  unsigned int getNumberOfFeatures() const;
  //! Remove every feature (as vpServo::kill()) and reset the plan.
  void clearFeatures();

  //! Intrinsics converting the pixel image bound into normalised coordinates.
  void setCameraParameters(const vpCameraParameters &cam);
  //! Image bound, pixels: every point must stay in [uMin, uMax] x [vMin, vMax] (non-empty, containing the principal
  //! point).
  void setImageBound(double uMin, double uMax, double vMin, double vMax);
  //! Per-axis twist bounds: \f$ |v_j| \le \f$ vMax (m/s) and \f$ |\omega_j| \le \f$ wMax (rad/s), both > 0.
  void setVelocityLimits(double vMax, double wMax);
  //! Per-axis twist bounds \e v_max (6 entries > 0: m/s for the translation, rad/s for the rotation).
  void setVelocityLimits(const vpColVector &v_max);
  //! Horizon length N (in [1, 200]) and step dt (in (0, 1] s). A new N resets the plan.
  void setHorizon(unsigned int N, double dt);

  /*!
    Solve one control step from the current features and return the first twist of the plan,
    \f$ \mathbf{v}_c = (v_x, v_y, v_z, \omega_x, \omega_y, \omega_z) \f$ (camera frame, m/s and rad/s), for
    vpRobot::setVelocity(vpRobot::CAMERA_FRAME, v_c). Throws vpServoException (task unchanged) without a feature or
    on an invalid feature.
  */
  vpColVector computeControlLaw();

  /*!
    Task error of the current features, as the classical vpServo with vpFeatureSphereSO3 computes it: for each
    feature \f$ (-(\mathbf{q}^* \boxminus \mathbf{q}),\ r - r^*) \f$ (3 rows each, radians and metres), 3M rows.
    Throws vpServoException without a feature.
  */
  vpColVector getError() const;

  //! Planned twists, N x 6, row k is \f$ \mathbf{v}_{c,k} \f$ (row 0 was returned by the last computeControlLaw()).
  vpMatrix getPredictedTwists() const;
  /*!
    Predicted image-plane points of the plan: (N+1) x 2M, row k holds \f$ (x_i, y_i) \f$ (normalised coordinates,
    NaN for a point at or behind the camera plane) of every point at stage k (row 0: the measurement).
  */
  vpMatrix getPredictedImagePoints() const;

  /*!
    Status, solver summary (iterations, times; no preprocessor time) and cost of each term of the last call. Statuses
    used here: STATUS_NONE, STATUS_CONVERGED, STATUS_ITERATION_LIMIT, STATUS_FALLBACK. Terms, in residual-row order:
    "feature_tangent", "feature_range", "image_bound", "distance" (each summed over the points), "twist" (effort) and
    "twist_change" (smoothness).
  */
  const vpServoNMPCSummary &getLastSolveSummary() const;

  //! Forget the plan (next call starts from zero twists).
  void reset();

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

#endif
