/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpAprilTagDetection.h
  \brief One AprilTag detection as a spherical measurement: pixel centre, bearing, two range estimates.
*/
#ifndef VP_APRILTAG_DETECTION_H
#define VP_APRILTAG_DETECTION_H

#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpAprilTagDetection
  \ingroup group_apriltag
  \brief Value type filled by vpAprilTagFeatureDetector for each detected tag.

  - centre: pixel of the tag centre, the intersection of the imaged diagonals (exact under perspective, unlike the
    mean of the corners vpDetectorBase::getCog(), which is off by about 3 px for a 0.16 m tag at 0.6 m tilted 30 deg);
  - corners and centre are in ViSP's pixel convention (pixel centres at integer coordinates): the apriltag library's
    +0.5 px convention is removed (measured: a 0.45 px bias in u and v on rendered tags otherwise);
  - bearing: unit vector \f$\mathbf{n} = (x, y, 1)/\|(x, y, 1)\|\f$ in the camera frame, \f$(x, y)\f$ the
    normalized coordinates of the centre;
  - rangePose: \f$\|p_{CO}\|\f$ of the pose from vpDetectorAprilTag::getPose() (NaN if the pose failed;
    ViSP computes it from the uncorrected corners, a 0.5 px shift that changes the range by far less than 1 %);
  - rangeSize: the paper's apparent-size estimate vpFeatureBuilderSphereSO3::rangeFromApparentSize() from the
    four corners' bounding box and the tag size.
*/
class VISPNMPC_EXPORT vpAprilTagDetection
{
public:
  int id = -1;                       //!< tag id decoded by the detector
  vpImagePoint centre;               //!< tag centre (pixels)
  std::vector<vpImagePoint> corners; //!< the four corners (pixels), detector order
  vpColVector bearing;               //!< unit bearing of the centre, camera frame
  double rangePose = 0.0;            //!< range from the tag pose (m), NaN when the pose failed
  double rangeSize = 0.0;            //!< range from the apparent size (m)
  vpHomogeneousMatrix cMo;           //!< tag pose from the detector (valid when poseValid)
  bool poseValid = false;            //!< true when getPose() succeeded
};

#endif
