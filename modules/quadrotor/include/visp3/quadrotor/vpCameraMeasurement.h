/*
 * One measurement of the target by the simulated camera.
 */
#ifndef VP_CAMERA_MEASUREMENT_H
#define VP_CAMERA_MEASUREMENT_H

#include <visp3/core/vpColVector.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpCameraMeasurement
  \ingroup group_quadrotor
  \brief What the simulated camera reports about the target at one control step.

  With \f$^C p = (X, Y, Z)\f$ the target in the camera frame: bearing \f$n = {}^C p / \|{}^C p\|\f$, range
  \f$r = \|{}^C p\|\f$, pixel \f$u = u_0 + f_x X/Z,\; v = v_0 + f_y Y/Z\f$ (no distortion). \c valid means the
  controller may use it: the target is in front of the camera, inside the image, and the sample was not dropped.
  When the sample has noise, \c bearing is recomputed from the noisy pixel, so pixel and bearing stay consistent.

  \code
  vpCameraMeasurement m = camera.measure(state.wMb(), target.position(t));
  if (m.valid) { double x = (m.u - cam.get_u0()) / cam.get_px(); }
  \endcode
*/
class VISPNMPC_EXPORT vpCameraMeasurement
{
public:
  //! An invalid measurement (bearing (0,0,1), range 0).
  vpCameraMeasurement();

  bool valid;          //!< Usable by a controller (in front, in image, not dropped, past the latency start-up).
  bool inFront;        //!< Target has Z > 0 in the camera frame.
  bool inImage;        //!< Pixel inside [0, width] x [0, height] and in front.
  bool dropped;        //!< Sample removed by the dropout model.
  double u;            //!< Pixel column [px].
  double v;            //!< Pixel row [px].
  vpColVector bearing; //!< Unit bearing in the camera frame (3).
  double range;        //!< Distance camera centre to target [m].
  vpColVector cP;      //!< Noise-free target position in the camera frame [m] (3).
  int stepIndex;       //!< Control step at which the sample was taken (differs from now under latency).
};

#endif
