/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpAprilTagFeatureDetector.h
  \brief AprilTag detection (vpDetectorAprilTag) turned into spherical features (vpFeatureSphereSO3).
*/
#ifndef VP_APRILTAG_FEATURE_DETECTOR_H
#define VP_APRILTAG_FEATURE_DETECTOR_H

#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpRect.h>
#include <visp3/detection/vpDetectorAprilTag.h>
#include <visp3/sphere/vpFeatureBuilderSphereSO3.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>
#include <visp3/vispnmpc_config.h>

#include <visp3/apriltag/vpAprilTagDetection.h>
#include <visp3/apriltag/vpAprilTagDetectorOptions.h>

/*!
  \class vpAprilTagFeatureDetector
  \ingroup group_apriltag
  \brief Detects AprilTags of known size in a grayscale image and returns, per tag, the spherical measurement
  (vpAprilTagDetection): centre pixel, unit bearing, range from the tag pose and from the apparent size.

  The feature the controllers use is the tag centre with one of the two ranges, built by
  buildFeature() with vpFeatureBuilderSphereSO3. The wall time of the last detect() (quad detection, decoding and
  pose estimation for every tag) is getLastDetectionTime().

  The wrapped vpDetectorAprilTag is configured by vpAprilTagDetectorOptions (defaults: family 36h11, one thread,
  quad decimate 1, edge refinement, no ROI; pose HOMOGRAPHY_VIRTUAL_VS). With \c useRoi, detect() first searches a
  region of interest around the expected tag (setRoiHint(), else the last detection, see vpAprilTagDetectorOptions)
  and falls back to the full frame when the ROI misses; getLastDetectionMode() and getLastRoi() tell what was done.

  \code
  vpCameraParameters cam(376, 376, 376, 240);
  vpAprilTagFeatureDetector detector(cam, 0.16); // 36h11, black border 0.16 m
  vpAprilTagDetection d;
  if (detector.detect(I, 0, d)) {                // tag id 0
    vpFeatureSphereSO3 s;
    detector.buildFeature(d, s, vpFeatureBuilderSphereSO3::RANGE_FROM_POSE);
  }
  \endcode
*/
class VISPNMPC_EXPORT vpAprilTagFeatureDetector
{
public:
  //! Largest image side the AprilTag library accepts (it asserts w, h < 32768).
  static constexpr unsigned int maxImageSide = 32767;
  //! Smallest image side accepted: the AprilTag library loops forever on a 1x1 image and crashes on a 6x2 one, and
  //! no tag fits in fewer pixels.
  static constexpr unsigned int minImageSide = 32;
  //! Largest image (pixels) the detector and the renderer accept: 64 Mpixel, bounds their memory.
  static constexpr unsigned long long maxImagePixels = 1ULL << 26;
  //! Smallest tag size (m) accepted: below, the pose estimation is numerically meaningless (1e-300 aborts in the SVD).
  static constexpr double minTagSize = 1e-4;
  //! Largest tag size (m) accepted.
  static constexpr double maxTagSize = 1e4;
  //! Largest focal length (pixels) accepted.
  static constexpr double maxFocal = 1e7;
  //! Largest principal-point magnitude (pixels) accepted.
  static constexpr double maxPrincipalPoint = 1e7;
  //! Pixel noise std to assume for the tag centre (e.g. vpTargetMotionEstimatorConfig::pixelNoise), px: rendered
  //! detections measured 0.05-0.12 px, so this is conservative by ~4x (detection is never exact).
  static constexpr double assumedPixelNoise = 0.5;
  //! Relative range noise std to assume for the pose range: rendered detections measured 0.05-0.18 % (max 1 %); a
  //! larger value makes a target-motion estimator lag an accelerating target.
  static constexpr double assumedRangeNoise = 0.005;

  /*!
    Check an image size against minImageSide, maxImageSide and maxImagePixels.
    \exception vpException::badValue naming \e what and the size.
  */
  static void checkImageSize(unsigned int width, unsigned int height, const char *what);
  /*!
    Check pinhole intrinsics: px, py finite in (0, maxFocal], u0, v0 finite with |u0|, |v0| <= maxPrincipalPoint.
    \exception vpException::badValue naming \e what and the bad value.
  */
  static void checkCamera(const vpCameraParameters &cam, const char *what);

  /*!
    \param cam : camera intrinsics without distortion (checkCamera()).
    \param tagSize : black border side \f$d\f$ (m) of every tag, in [minTagSize, maxTagSize].
    \param family : tag family.
    \exception vpException::badValue on bad intrinsics or a tag size out of range or non-finite.
  */
  vpAprilTagFeatureDetector(const vpCameraParameters &cam, double tagSize,
                            vpDetectorAprilTag::vpAprilTagFamily family = vpDetectorAprilTag::TAG_36h11);
  /*!
    As above with every setting from \e options (its family included).
    \exception vpException::badValue on bad intrinsics, tag size or options (vpAprilTagDetectorOptions::validate()).
  */
  vpAprilTagFeatureDetector(const vpCameraParameters &cam, double tagSize, const vpAprilTagDetectorOptions &options);

  //! How the last detect() found its result.
  enum vpDetectionMode
  {
    DETECTION_NONE,           //!< no detect() yet, or an empty image
    DETECTION_FULL_FRAME,     //!< full frame only (no ROI: useRoi off or nothing to seed it)
    DETECTION_ROI,            //!< the ROI gave the wanted tag
    DETECTION_ROI_FULL_FRAME, //!< the ROI missed, the full frame was detected
    DETECTION_ROI_MISSED      //!< the ROI missed and fallbackFullFrame is off
  };

  /*!
    Apply \e options (validated first: on error nothing changes). A new family recreates the wrapped detector;
    the ROI track is forgotten.
    \exception vpException::badValue from vpAprilTagDetectorOptions::validate().
  */
  void setOptions(const vpAprilTagDetectorOptions &options);
  //! The current options.
  const vpAprilTagDetectorOptions &getOptions() const { return m_options; }

  /*!
    Expected position of the tag in the next image (used by the next detect() only, when useRoi is on): the ROI is
    the square of half side \e radius (pixels, already grown by the caller's uncertainty; at least roiMinSide / 2)
    centred on \e centre (full-image pixels). It replaces the ROI seeded by the last detection.
    \exception vpException::badValue on a non-finite centre or a radius not finite and > 0 (no hint kept).
  */
  void setRoiHint(const vpImagePoint &centre, double radius);
  //! Drop a hint given by setRoiHint() and the last detections: the next detect() searches the full frame.
  void resetRoi();

  /*!
    Detect every tag in \e I (an empty image has none). Detections whose pose fails keep rangePose = NaN and poseValid =
    false; detections touching the image border are dropped (setBorderMargin()). With useRoi, the ROI is accepted
    when it holds at least one tag (the ROI follows all the tags of the last detection). \return the detections of
    this image (valid until the next call). \exception vpException::badValue if the image is larger than
    checkImageSize() accepts.
  */
  const std::vector<vpAprilTagDetection> &detect(const vpImage<unsigned char> &I);

  /*!
    Detect the tags in \e I and return the one with \e id (any tag when id < 0, the first in detector order).
    With useRoi, the ROI follows that tag and is accepted only when it holds it. Several tags of the requested id in
    the searched image are ambiguous (which one is the target cannot be told): the frame counts as not detected.
    \return true if found (exactly one tag of id \e id); \e d is unchanged otherwise.
  */
  bool detect(const vpImage<unsigned char> &I, int id, vpAprilTagDetection &d);

  /*!
    Build the feature of a detection: its bearing with the range chosen by \e method. RANGE_FROM_POSE falls back to
    the apparent size when the pose failed.
    \exception vpFeatureException if the chosen range is not finite and > 0 (s unchanged).
  */
  void buildFeature(const vpAprilTagDetection &d, vpFeatureSphereSO3 &s,
                    vpFeatureBuilderSphereSO3::vpRangeMethod method = vpFeatureBuilderSphereSO3::RANGE_FROM_POSE) const;

  /*!
    Reject detections with a corner closer than \e px pixels to the image border (default 2; 0 keeps all). A tag
    cut by the border can still be decoded with the border as its edge: measured on the gate sequence, such
    detections put the centre 3 to 4 px off; rejecting them turns them into outages.
    \exception vpException::badValue on a negative or non-finite margin.
  */
  void setBorderMargin(double px);
  //! Border margin (pixels), see setBorderMargin().
  double getBorderMargin() const { return m_borderMargin; }

  //! How the last detect() found its result (vpDetectionMode).
  vpDetectionMode getLastDetectionMode() const { return m_lastMode; }
  //! ROI of the last detect() in full-image pixels (empty when no ROI was searched).
  const vpRect &getLastRoi() const { return m_lastRoi; }

  //! Wall time of the last detect() call (ms).
  double getLastDetectionTime() const { return m_lastMs; }
  //! Detections of the last detect() call.
  const std::vector<vpAprilTagDetection> &getDetections() const { return m_detections; }
  //! The wrapped ViSP detector (display of the tags; prefer setOptions() for its settings, which it overrides).
  vpDetectorAprilTag &getDetector() { return m_detector; }
  //! Camera intrinsics.
  const vpCameraParameters &getCameraParameters() const { return m_cam; }
  //! Tag size \f$d\f$ (m).
  double getTagSize() const { return m_tagSize; }

private:
  void applyOptions();
  // Detect in I (origin (u0, v0) of I in the full image, full size W x H) at decimation dec; appends the accepted
  // detections, in full-image pixels, to m_detections.
  void detectIn(const vpImage<unsigned char> &I, unsigned int u0, unsigned int v0, float dec);
  bool hasWanted(int id) const;
  double adaptiveDecimation(double base) const;
  bool roiFor(unsigned int W, unsigned int H, vpRect &roi) const;
  void track(int id);
  void run(const vpImage<unsigned char> &I, int id);

  vpCameraParameters m_cam;
  double m_tagSize;
  vpAprilTagDetectorOptions m_options;
  vpDetectorAprilTag m_detector;
  std::vector<vpAprilTagDetection> m_detections;
  double m_lastMs = 0.0;
  double m_borderMargin = 2.0;
  // ROI state: the hint of the next detect(), the last two tracked centres and box sides, the frames since.
  bool m_hasHint = false;
  vpImagePoint m_hintCentre;
  double m_hintRadius = 0.0;
  bool m_hasTrack = false, m_hasPrevTrack = false;
  vpImagePoint m_trackCentre, m_prevTrackCentre;
  double m_trackSide = 0.0;
  unsigned int m_trackAge = 0;
  vpDetectionMode m_lastMode = DETECTION_NONE;
  vpRect m_lastRoi;
  //! The region of interest copied out of the frame: a working buffer, not state (a copy of the detector starts with
  //! an empty one; copying ViSP 3.5's empty vpImage would pass a null pointer to memcpy).
  struct vpCropBuffer
  {
    vpImage<unsigned char> I;
    vpCropBuffer() = default;
    vpCropBuffer(const vpCropBuffer &) {}
    vpCropBuffer &operator=(const vpCropBuffer &) { return *this; }
  };
  vpCropBuffer m_crop;
  float m_currentDecimation = 1.0f;
};

#endif
