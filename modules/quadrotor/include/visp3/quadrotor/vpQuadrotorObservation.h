/*
 * What a quadrotor visual-servo controller receives at each control step.
 */
#ifndef VP_QUADROTOR_OBSERVATION_H
#define VP_QUADROTOR_OBSERVATION_H

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpQuadrotorObservation
  \ingroup group_quadrotor
  \brief Input of a vpQuadrotorController at one control step: the (possibly noisy, delayed, missing) target
  measurement and the vehicle's measured velocity and attitude.

  Frames (\ref design "doc/design.md"): \c bearing in the camera frame C (unit), \c v_W in W, \c q_WB maps B into W.
  When \c measurementValid is false, \c u, \c v, \c bearing and \c range hold the last delivered values and must
  not be used as fresh information.

  \code
  vpColVector u = controller.computeCommand(obs, obs.time);
  if (obs.measurementValid) { std::cout << obs.range << std::endl; }
  \endcode
*/
class VISPNMPC_EXPORT vpQuadrotorObservation
{
public:
  //! Invalid measurement, zero velocity, identity attitude.
  vpQuadrotorObservation();

  double time;                  //!< Control time [s].
  bool measurementValid;        //!< A fresh target measurement arrived this step.
  double u;                     //!< Target pixel column [px].
  double v;                     //!< Target pixel row [px].
  vpColVector bearing;          //!< Unit bearing of the target in the camera frame (3).
  double range;                 //!< Measured camera-to-target range [m].
  vpColVector v_W;              //!< Measured vehicle velocity in W [m/s] (3).
  vpQuaternionVector q_WB;      //!< Measured attitude (x, y, z, w).
  bool targetVelocityKnown;     //!< \c targetVelocity_W is meaningful.
  vpColVector targetVelocity_W; //!< Target velocity in W [m/s] (3), if known.
};

#endif
