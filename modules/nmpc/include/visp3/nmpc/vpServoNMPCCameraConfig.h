/*
 * Configuration of vpServoNMPCCamera (model predictive spherical IBVS of a velocity-controlled camera).
 * GPL-2.0-or-later.
 */
#ifndef VP_SERVO_NMPC_CAMERA_CONFIG_H
#define VP_SERVO_NMPC_CAMERA_CONFIG_H

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpServoNMPCCameraConfig
  \ingroup group_nmpc
  \brief All parameters of vpServoNMPCCamera, with their defaults (doc/nmpc_camera.md).

  Units: metres, seconds, radians, pixels. A weight \f$ w \f$ contributes \f$ w\,e^2 \f$ to the cost (the term
  costs of vpServoNMPCSummary are these sums). The defaults fit ViSP's 4-point target (a 0.2 m square) seen at 1 m
  by a 640x480 camera with \f$ f = 600 \f$ px, controlled at 25 Hz.

  \code
  vpServoNMPCCameraConfig cfg;
  cfg.horizon = 20;
  cfg.twistMax = vpColVector({0.2, 0.2, 0.2, 0.5, 0.5, 0.5});
  vpServoNMPCCamera task(cfg); // throws vpServoException if cfg is invalid
  \endcode
*/
class VISPNMPC_EXPORT vpServoNMPCCameraConfig
{
public:
  //! Throws vpServoException with a message naming the first invalid parameter.
  void validate() const;
  //! The default of twistMax: (0.5, 0.5, 0.5, 1, 1, 1).
  static vpColVector defaultTwistMax();

  // Horizon
  unsigned int horizon = 10; //!< N, number of control intervals, in [1, 200]
  double dt = 0.04;          //!< \f$\Delta t\f$, s, in (0, 1]: the twist is held over each interval

  // Camera and image bound
  vpCameraParameters cam{600.0, 600.0, 320.0, 240.0}; //!< intrinsics converting the pixel bound (px, py > 0)
  double boundUMin = 10.0;  //!< image bound, pixels: every point must satisfy uMin <= u <= uMax
  double boundUMax = 630.0; //!< (the bound must contain the principal point)
  double boundVMin = 10.0;  //!< vMin <= v <= vMax
  double boundVMax = 470.0; //!< (default: a 10 px margin in a 640x480 image)

  // Objective weights (>= 0)
  double weightTangent = 1.0; //!< on the squared tangent error \f$ \|n_i \boxminus n^*_i\|^2 \f$ (rad^2) of each point
  double weightRange = 1.0;   //!< on \f$ (r_i - r^*_i)^2 \f$ (m^2)
  double terminalWeight = 10.0;         //!< factor on the tangent and range terms of the last stage (>= 0)
  double weightTranslation = 0.02;      //!< effort, on \f$ v^2 \f$ per axis ((m/s)^2)
  double weightRotation = 0.02;         //!< effort, on \f$ \omega^2 \f$ per axis ((rad/s)^2)
  double weightTranslationChange = 0.5; //!< smoothness, on \f$ (v_k - v_{k-1})^2 \f$ per axis
  double weightRotationChange = 0.5;    //!< smoothness, on \f$ (\omega_k - \omega_{k-1})^2 \f$ per axis

  // Soft constraints
  double weightImageBound = 1e5; //!< on the squared image-bound violation (normalised image units)
  //! Half-width \f$ a \f$ of the image-bound hinge, normalised units (default 0.01, 6 px): the penalty ramps in
  //! from \f$ a \f$ inside the bound and is exactly zero further inside.
  double imageBoundSmoothing = 0.01;
  double distanceMin = 0.2;        //!< \f$ r_{min} \f$: every point at least this far from the camera centre, m (>= 0)
  double weightDistance = 1e5;     //!< on the squared distance violation (m)
  double distanceSmoothing = 0.02; //!< half-width of the distance hinge, m (> 0)

  // Hard bounds of the decision variables (> 0)
  //! Per-axis bound of the twist \f$ |v_{c,j}| \le \f$ twistMax[j], \f$ v_c = (v_x, v_y, v_z, \omega_x, \omega_y,
  //! \omega_z) \f$ (6 entries, m/s and rad/s, > 0; default 0.5 m/s and 1 rad/s)
  vpColVector twistMax = defaultTwistMax();

  // Solver
  //! Levenberg-Marquardt iteration cap per control step, in [1, 1000] (default 3: the warm-started solve takes
  //! about one iteration; the cap bounds the few long solves, about 3 % of the control steps of the hard-pose
  //! flights of doc/nmpc_camera.md, which are the same with 2, 5 or 10, to a step or two)
  unsigned int maxIterations = 3;
  //! Wall-time cap of one solve, s (> 0), checked between iterations: a safeguard only (default 20 ms; a capped
  //! solve of N = 10 takes about 0.5 ms of CPU time), so the result does not depend on the machine's load.
  double maxSolveTime = 0.02;
};

#endif
