/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpFeatureBuilderSphereSO3.h
  \brief Builders of vpFeatureSphereSO3 from ViSP measurements (point, image point, AprilTag detection).
*/
#ifndef VP_FEATURE_BUILDER_SPHERE_SO3_H
#define VP_FEATURE_BUILDER_SPHERE_SO3_H

#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpPoint.h>
#include <visp3/detection/vpDetectorAprilTag.h>
#include <visp3/vispnmpc_config.h>

#include <visp3/sphere/vpFeatureSphereSO3.h>

/*!
  \class vpFeatureBuilderSphereSO3
  \ingroup group_sphere
  \brief Static functions building a vpFeatureSphereSO3, in the style of vpFeatureBuilder::create().

  For an AprilTag the point is the tag centre (vpDetectorBase::getCog()) and the range comes from one of two
  methods (vpRangeMethod):
  - RANGE_FROM_POSE: the norm of the translation of the tag pose \f${}^C M_O\f$ estimated by
    vpDetectorAprilTag::getPose();
  - RANGE_FROM_APPARENT_SIZE: the paper's estimate from the tag's axis-aligned bounding box of width \f$w\f$ and
    height \f$h\f$ (pixels), the tag size \f$d\f$ (m) and the focal lengths:
    \f[ r = \left\| \boldsymbol{\rho}\, \frac{d}{\max(w/p_x,\ h/p_y)} \right\|, \qquad
        \boldsymbol{\rho} = \mathbf{K}^{-1}(u, v, 1)^\top = (x, y, 1)^\top , \f]
    where \f$(u, v)\f$ is the centre. \f$d/\max(\cdot)\f$ is the depth of a fronto-parallel tag and
    \f$\|\boldsymbol{\rho}\|\f$ turns depth into range. A tag rotated about the optical axis has a larger bounding
    box, so this underestimates the range (by up to \f$\sqrt{2}\f$ at 45 degrees); a tilted tag overestimates it.

  \code
  vpDetectorAprilTag detector(vpDetectorAprilTag::TAG_36h11);
  if (detector.detect(I) && detector.getNbObjects() > 0) {
    vpFeatureSphereSO3 s;
    vpFeatureBuilderSphereSO3::create(s, cam, detector, 0, 0.16, vpFeatureBuilderSphereSO3::RANGE_FROM_POSE);
  }
  \endcode
*/
class VISPNMPC_EXPORT vpFeatureBuilderSphereSO3
{
public:
  //! How the range of an AprilTag feature is obtained.
  enum vpRangeMethod
  {
    RANGE_FROM_POSE,         //!< norm of the translation of the tag pose (vpDetectorAprilTag::getPose())
    RANGE_FROM_APPARENT_SIZE //!< the paper's bounding-box estimate (rangeFromApparentSize())
  };

  /*!
    From a point with up-to-date camera-frame coordinates (vpPoint::changeFrame() or track()).
    \exception vpFeatureException if the coordinates are zero or non-finite (s unchanged).
  */
  static void create(vpFeatureSphereSO3 &s, const vpPoint &P);

  /*!
    From a pixel, the camera intrinsics and a range (m).
    \exception vpFeatureException on non-finite input or range \f$\le 0\f$ (s unchanged).
  */
  static void create(vpFeatureSphereSO3 &s, const vpCameraParameters &cam, const vpImagePoint &ip, double range);

  /*!
    From detection \e tagIndex of a detector after vpDetectorAprilTag::detect().
    \param s : feature to build (unchanged on error).
    \param cam : camera intrinsics used by the detection.
    \param detector : detector holding the detections.
    \param tagIndex : index of the detection, < detector.getNbObjects().
    \param tagSize : side of the tag's black square \f$d\f$ (m), > 0.
    \param method : range method.
    \exception vpFeatureException::badInitializationError on an invalid index, size, or a failed pose.
  */
  static void create(vpFeatureSphereSO3 &s, const vpCameraParameters &cam, vpDetectorAprilTag &detector,
                     size_t tagIndex, double tagSize, vpRangeMethod method = RANGE_FROM_POSE);

  /*!
    From a target centre pixel and its outline pixels (e.g. a tag's four corners), with the apparent-size range
    rangeFromApparentSize().
    \exception vpFeatureException::badInitializationError on fewer than 2 corners, a degenerate box or a bad size.
  */
  static void create(vpFeatureSphereSO3 &s, const vpCameraParameters &cam, const vpImagePoint &centre,
                     const std::vector<vpImagePoint> &corners, double tagSize);

  /*!
    The paper's range estimate \f$r = \|\boldsymbol{\rho}\,d / \max(w/p_x, h/p_y)\|\f$ (see the class description).
    \param cam : camera intrinsics (\f$p_x, p_y\f$ are the focal lengths in pixels).
    \param centre : pixel of the target centre.
    \param corners : pixels of the target outline; their axis-aligned bounding box gives \f$w, h\f$.
    \param size : metric size \f$d\f$ of the target (m), > 0.
    \exception vpFeatureException::badInitializationError on a degenerate box, fewer than 2 corners or bad size.
  */
  static double rangeFromApparentSize(const vpCameraParameters &cam, const vpImagePoint &centre,
                                      const std::vector<vpImagePoint> &corners, double size);
};

#endif
