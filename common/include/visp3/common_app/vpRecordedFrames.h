/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpRecordedFrames.h
  \brief The frames of a recorded AprilTag sequence, by index: read, checked, detected; a frame that cannot be used
  is reported and becomes an outage, never skipped (frame k always goes with state row k).
*/
#ifndef VP_RECORDED_FRAMES_H
#define VP_RECORDED_FRAMES_H

#include <visp3/apriltag/vpAprilTagDetection.h>
#include <visp3/apriltag/vpAprilTagFeatureDetector.h>
#include <visp3/apriltag/vpAprilTagSequence.h>
#include <visp3/core/vpImage.h>

#include <cmath>
#include <string>

//! Number of frames to process: all of the sequence's, or at most \e maxFrames when > 0.
int vpRecordedFrameCount(const vpAprilTagSequence &seq, int maxFrames);

/*!
  Reads frame \e k (file seq.getFramePath(k)) into \e I. A missing, unreadable or wrongly sized frame is not skipped
  but reported: returns an empty string on success, else why the frame cannot be used.
*/
std::string vpReadRecordedFrame(const vpAprilTagSequence &seq, unsigned int k, vpImage<unsigned char> &I);

//! The short status of a frame for commands.csv: ok, or the first words of the reason vpReadRecordedFrame() gave.
std::string vpRecordedFrameStatus(const std::string &reason);

/*!
  One frame of a recorded sequence, read and detected: \e problem is empty when the frame (image and state row) is
  usable, \e found when the tag was detected with a usable range; \e detectMs is the detection time (NaN if not run).
*/
struct vpRecordedFrame
{
  std::string problem;
  bool ok = false, found = false;
  double detectMs = NAN;
};

/*!
  Reads frame \e k into \e I and detects the sequence's tag into \e d. A bad state row or image is reported on
  stderr ("counted as an outage") and not detected.
*/
vpRecordedFrame vpDetectRecordedFrame(const vpAprilTagSequence &seq, unsigned int k,
                                      vpAprilTagFeatureDetector &detector, vpImage<unsigned char> &I,
                                      vpAprilTagDetection &d);

#endif
