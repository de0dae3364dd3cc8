/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpAprilTagDetectorOptions.h
  \brief Settings of vpAprilTagFeatureDetector: AprilTag library settings and the region-of-interest (ROI) search.
*/
#ifndef VP_APRILTAG_DETECTOR_OPTIONS_H
#define VP_APRILTAG_DETECTOR_OPTIONS_H

#include <visp3/detection/vpDetectorAprilTag.h>
#include <visp3/vispnmpc_config.h>

/*!
  \class vpAprilTagDetectorOptions
  \ingroup group_apriltag
  \brief Every setting of vpAprilTagFeatureDetector in one place, with the defaults at the declaration.

  The defaults reproduce the detector's historic behaviour: full-frame detection at quad decimation 1, one thread,
  edge refinement on, family 36h11, no ROI. Set \c useRoi to search a region of interest first:

  - the ROI is the square of half side \f$h\f$ centred on the expected tag centre \f$c\f$. With a caller hint
    (vpAprilTagFeatureDetector::setRoiHint(), e.g. the controller's predicted feature grown by its uncertainty)
    \f$c\f$ and \f$h\f$ are the hint's centre and radius. Without one, \f$c\f$ is the centre of the last
    detection's corner box (side \f$s\f$, the larger of its width and height), moved by the last centre
    displacement when \c roiPredictMotion and the two previous frames were both detected, and
    \f$h = \frac{s}{2}(1 + \mathrm{roiGrowth}) + \mathrm{roiMarginPx}\f$; the last detection seeds the ROI for at
    most \c roiMaxAge frames after it.
  - \f$h \ge \mathrm{roiMinSide}/2\f$; the square's origin is moved down to a multiple of 8 pixels (the AprilTag
    library thresholds by 4 x 4 tiles counted from the image origin: aligned, the ROI sees the tiles of the full
    frame and, at the same decimation, gives the full frame's detection of a tag inside it); clipped to the image;
  - the ROI is detected at \c roiDecimation; a tag with a corner closer than the border margin to the ROI's edge is
    not accepted (it may be cut by the ROI), and neither is a ROI without the wanted tag: then, with
    \c fallbackFullFrame, the full frame is detected at \c decimation.

  Results are always in full-image pixels; the pose is computed with the principal point shifted by the ROI
  origin, which is the same camera seen from the crop: corners, centre and pose keep the sub-pixel accuracy of a
  full-frame detection at decimation 1.

  \code
  vpAprilTagDetectorOptions o;
  o.useRoi = true;     // search around the last detection first
  o.decimation = 2.0;  // full-frame fallback at half resolution
  vpAprilTagFeatureDetector detector(cam, 0.5, o); // validates o
  \endcode
*/
class VISPNMPC_EXPORT vpAprilTagDetectorOptions
{
public:
  //! Tag family (vpDetectorAprilTag::vpAprilTagFamily).
  vpDetectorAprilTag::vpAprilTagFamily family = vpDetectorAprilTag::TAG_36h11;
  //! Quad decimation of a full-frame detection, in [1, 8]: 2 halves the image sides for the quad search (the edges
  //! are then refined at full resolution when \c refineEdges); faster, misses smaller tags. With \c useRoi this is
  //! the decimation of the frames without a recent detection (first frame, ROI missed, tag lost), the detector's
  //! worst case. The decimation that leaves about 376 px of width (2 at 752 x 480, 3 at 1280 x 640) detects, on the
  //! scenario flights of bench-apriltag, every frame decimation 1 does (the first frame of the stationary approach
  //! included: a 22 px tag at 752 x 480) at a quarter to a sixth of its cost (doc/latency.md).
  double decimation = 1.0;
  //! Threads of the AprilTag library, in [1, 64] (1: the machine is shared; the pool is per detector).
  int threads = 1;
  //! Refine the quad edges on the full-resolution image (sub-pixel corners when decimating).
  bool refineEdges = true;
  //! Search a region of interest around the expected tag first.
  bool useRoi = false;
  //! Quad decimation inside the ROI, in [1, 8].
  double roiDecimation = 1.0;
  //! Fixed margin (pixels, in [0, 10000]) added to the half side of a ROI seeded by the last detection.
  double roiMarginPx = 24.0;
  //! Adaptive decimation (pixels; 0 = off, else in [16, 10000]): while the last detection (at most 20 frames old)
  //! has a box side \f$s\f$ larger than twice this value, the ROI and the full-frame fallback are searched at
  //! decimation \f$\max(d, \min(4, \lfloor s / \mathrm{adaptiveDecimationSide} \rfloor))\f$, \f$d\f$ being
  //! roiDecimation or decimation: a near tag then costs about what a far one does, and a frame that lost a near tag
  //! is searched at that decimation too. Corners are refined on the full-resolution pixels (\c refineEdges).
  double adaptiveDecimationSide = 0.0;
  //! Relative growth (in [0, 100]) of a ROI seeded by the last detection: the half side is (1 + roiGrowth) times
  //! half the box side, plus roiMarginPx.
  double roiGrowth = 0.5;
  //! Smallest ROI side (pixels, in [8, 32767]).
  double roiMinSide = 64.0;
  //! Frames after a detection during which it seeds the ROI, in [1, 1000] (1: only the next frame).
  unsigned int roiMaxAge = 1;
  //! Move a ROI seeded by the last detection by the last centre displacement (constant image velocity).
  bool roiPredictMotion = true;
  //! Detect the full frame (at \c decimation) when the ROI has not given the wanted tag.
  bool fallbackFullFrame = true;

  /*!
    Check every field against the ranges documented above.
    \exception vpException::badValue naming the first bad field and its value.
  */
  void validate() const;
};

#endif
