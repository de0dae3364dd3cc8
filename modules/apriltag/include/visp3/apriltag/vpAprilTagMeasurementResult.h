/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpAprilTagMeasurementResult.h
  \brief Output of one render + detect step of vpAprilTagMeasurement, with the true values beside it.
*/
#ifndef VP_APRILTAG_MEASUREMENT_RESULT_H
#define VP_APRILTAG_MEASUREMENT_RESULT_H

#include <visp3/core/vpColVector.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpAprilTagMeasurementResult
  \ingroup group_apriltag
  \brief What the image-in-the-loop camera measured at one step (detected values) and what it should have measured
  (true values from the poses), so that a log can record both.

  When \c valid is false (tag not detected: outside the image, too small, too oblique, or no usable range) the
  detected fields keep NaN and must not be used; the true fields are always filled.
*/
class VISPNMPC_EXPORT vpAprilTagMeasurementResult
{
public:
  bool valid = false;     //!< the tag was detected and has a usable range
  int id = -1;            //!< decoded id of the detection
  double u = 0.0;         //!< detected tag centre, pixel column
  double v = 0.0;         //!< detected tag centre, pixel row
  vpColVector bearing;    //!< detected unit bearing, camera frame (3)
  double range = 0.0;     //!< range used for the feature (m): rangePose, or rangeSize per the range method
  double rangePose = 0.0; //!< range from the tag pose (m)
  double rangeSize = 0.0; //!< range from the apparent size (m)
  double detectMs = 0.0;  //!< wall time of the detection (ms)
  double renderMs = 0.0;  //!< wall time of the rendering (ms)
  bool roi = false;       //!< the detection came from the region of interest alone (no full-frame search)

  double trueU = 0.0;       //!< true projection of the tag centre, pixel column (meaningless if !trueInFront)
  double trueV = 0.0;       //!< true projection of the tag centre, pixel row
  vpColVector trueBearing;  //!< true unit bearing, camera frame (3)
  double trueRange = 0.0;   //!< true camera-to-tag-centre distance (m)
  bool trueInFront = false; //!< tag centre in front of the camera
  bool trueInImage = false; //!< tag centre projects inside the image
};

#endif
