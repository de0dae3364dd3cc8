/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpRecordedFrames.h>

#include <algorithm>
#include <iostream>
#include <sstream>

#include <sys/stat.h>

int vpRecordedFrameCount(const vpAprilTagSequence &seq, int maxFrames)
{
  return maxFrames > 0 ? std::min<int>(maxFrames, static_cast<int>(seq.getNbFrames())) : seq.getNbFrames();
}

std::string vpReadRecordedFrame(const vpAprilTagSequence &seq, unsigned int k, vpImage<unsigned char> &I)
{
  const std::string path = seq.getFramePath(k);
  struct stat st;
  if (stat(path.c_str(), &st) != 0)
    return "missing";
  try {
    vpAprilTagSequence::readImage(path, I);
  } catch (const vpException &e) {
    return "unreadable (" + e.getStringMessage() + ")";
  }
  if (I.getWidth() != seq.getWidth() || I.getHeight() != seq.getHeight()) {
    std::ostringstream os;
    os << "wrong size " << I.getWidth() << "x" << I.getHeight() << " (camera.xml: " << seq.getWidth() << "x"
       << seq.getHeight() << ")";
    return os.str();
  }
  return std::string();
}

std::string vpRecordedFrameStatus(const std::string &reason)
{
  if (reason.empty())
    return "ok";
  std::string t = reason.substr(0, reason.find(" ("));
  std::replace(t.begin(), t.end(), ' ', '_');
  return t;
}

vpRecordedFrame vpDetectRecordedFrame(const vpAprilTagSequence &seq, unsigned int k,
                                      vpAprilTagFeatureDetector &detector, vpImage<unsigned char> &I,
                                      vpAprilTagDetection &d)
{
  vpRecordedFrame f;
  f.problem = seq.getState(k).valid ? vpReadRecordedFrame(seq, k, I)
                                    : "bad_state (non-finite or non-unit vehicle state in states.csv)";
  f.ok = f.problem.empty();
  if (!f.ok) {
    std::cerr << "warning: frame " << k << " (" << seq.getFramePath(k) << "): " << f.problem << "; counted as an outage"
              << std::endl;
    return f;
  }
  f.found = detector.detect(I, seq.getTagId(), d) && (d.poseValid || std::isfinite(d.rangeSize));
  f.detectMs = detector.getLastDetectionTime();
  return f;
}
