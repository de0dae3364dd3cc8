/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpAprilTagMeasurement.h
  \brief Image-in-the-loop camera: render the AprilTag target for the simulated poses, detect it, measure it.
*/
#ifndef VP_APRILTAG_MEASUREMENT_H
#define VP_APRILTAG_MEASUREMENT_H

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/sphere/vpFeatureBuilderSphereSO3.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/vispnmpc_config.h>

#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagMeasurementResult.h>
#include <visp3/apriltag/vpAprilTagRenderer.h>

/*!
  \class vpAprilTagMeasurement
  \ingroup group_apriltag
  \brief Replaces a point-target measurement by rendered images: for the camera pose \f${}^W\mathbf{M}_C\f$ and the
  target pose \f${}^W\mathbf{M}_O\f$ it renders the camera view (vpAprilTagRenderer, \f${}^C\mathbf{M}_O =
  {}^W\mathbf{M}_C^{-1}\,{}^W\mathbf{M}_O\f$), detects the tag (vpAprilTagFeatureDetector) and returns pixel, bearing,
  range, validity and timings, next to the true values (vpAprilTagMeasurementResult).

  Defaults sized for the scenarios of doc/simulator.md (a 20 m approach down to r* = 2 m): tag 36h11 id 0 with a
  1.0 m black border on a 1.5 m white square (about 19 px wide at 20 m with fx = 376, 190 px at 2 m), background
  30 m square 3 m behind the target, range from the tag pose. Change them through getRenderer() (setTarget(), then
  call setTagSize() so that the detector uses the same size, or simply setTag()) and setRangeMethod().

  Target orientation: targetPose() places the tag upright (its \f$y_O\f$ along \f$-z_W\f$), facing a viewer who looks
  along the horizontal direction of yaw \f$\psi\f$ (\f$\psi = 0\f$: the viewer looks along \f$+x_W\f$, which is how
  all three scenarios approach their target).

  \code
  vpAprilTagMeasurement cam(vpCameraParameters(376, 376, 376, 240), 752, 480);
  // each control step, with wMb from the simulator and bMc the camera extrinsics:
  const vpAprilTagMeasurementResult &m = cam.measure(wMb * bMc, vpAprilTagMeasurement::targetPose(p_target_W));
  if (m.valid) {
    vpFeatureSphereSO3 s;
    cam.buildFeature(s); // bearing + range of this detection
  }
  \endcode
*/
class VISPNMPC_EXPORT vpAprilTagMeasurement
{
public:
  /*!
    \param cam : intrinsics without distortion (the same the detector uses).
    \param width, height : image size (pixels).
    \exception vpException::badValue on a zero image size.
  */
  vpAprilTagMeasurement(const vpCameraParameters &cam, unsigned int width, unsigned int height);

  /*!
    Render, detect and measure. The detection with the renderer's tag id is used; others are ignored.
    \param wMc : camera pose in the world.
    \param wMo : target pose in the world (frame O of vpAprilTagRenderer).
    \return the result (also getLastResult()), valid until the next call.
  */
  const vpAprilTagMeasurementResult &measure(const vpHomogeneousMatrix &wMc, const vpHomogeneousMatrix &wMo);

  /*!
    Build the feature of the last valid measurement (bearing, range).
    \exception vpFeatureException if the last measurement is not valid (s unchanged).
  */
  void buildFeature(vpFeatureSphereSO3 &s) const;

  /*!
    Pose of an upright target centred at \e p_W (3) facing a viewer looking along yaw \e yaw (rad) in the
    horizontal plane.
    \exception vpException::dimensionError if p_W does not have 3 elements.
  */
  static vpHomogeneousMatrix targetPose(const vpColVector &p_W, double yaw = 0.0);

  /*!
    Change the rendered tag and the detector together: 36h11 tag \e id with black border \e tagSize (m) on a white
    square of 1.5 \e tagSize (the default target is 1.0 m; 0.5 m suits the gate scenario, where the vehicle comes
    within 1 m of the target).
    \exception vpException::badValue on a non-positive size or a bad id (nothing changed).
  */
  void setTag(double tagSize, int id = 0);

  /*!
    Set the tag size the detector assumes (must match the rendered tag, see getRenderer().getTagSize()).
    \exception vpException::badValue on a non-positive size.
  */
  void setTagSize(double tagSize);
  /*!
    Detector settings (vpAprilTagDetectorOptions: decimation, threads, edge refinement, family, ROI), kept by
    setTag() and setTagSize(). The family must be the rendered one (getRenderer().getFamily()).
    \exception vpException::badValue on invalid options or another family than the renderer's (nothing changed).
  */
  void setDetectorOptions(const vpAprilTagDetectorOptions &options);
  /*!
    Expected tag position in the next image (full-image pixels) and the ROI half side \e radius (pixels), used by
    the next measure() when the ROI is on (vpAprilTagFeatureDetector::setRoiHint()).
    \exception vpException::badValue on a non-finite centre or a radius not finite and > 0.
  */
  void setRoiHint(const vpImagePoint &centre, double radius) { m_detector.setRoiHint(centre, radius); }
  //! Range used in results and features: from the pose (default) or from the apparent size.
  void setRangeMethod(vpFeatureBuilderSphereSO3::vpRangeMethod method) { m_method = method; }

  //! The renderer (target, background, blur, noise).
  vpAprilTagRenderer &getRenderer() { return m_renderer; }
  //! The detector (vpDetectorAprilTag settings through getDetector().getDetector()).
  vpAprilTagFeatureDetector &getDetector() { return m_detector; }
  //! The image of the last measure().
  const vpImage<unsigned char> &getImage() const { return m_I; }
  //! The last result.
  const vpAprilTagMeasurementResult &getLastResult() const { return m_result; }
  //! The detection of the last valid measurement (corners, pose).
  const vpAprilTagDetection &getLastDetection() const { return m_detection; }

private:
  vpAprilTagRenderer m_renderer;
  vpAprilTagFeatureDetector m_detector;
  vpFeatureBuilderSphereSO3::vpRangeMethod m_method = vpFeatureBuilderSphereSO3::RANGE_FROM_POSE;
  vpImage<unsigned char> m_I;
  vpAprilTagMeasurementResult m_result;
  vpAprilTagDetection m_detection;
};

#endif
