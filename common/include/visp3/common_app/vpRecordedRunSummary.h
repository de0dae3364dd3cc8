/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpRecordedRunSummary.h
  \brief What a recorded-sequence run reports: the detection columns of commands.csv, the per-run counters, and
  summary.json written last.
*/
#ifndef VP_RECORDED_RUN_SUMMARY_H
#define VP_RECORDED_RUN_SUMMARY_H

#include <visp3/apriltag/vpAprilTagDetection.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpRecordedFrames.h>
#include <visp3/sphere/vpFeatureSphereSO3.h>

#include <ostream>
#include <string>
#include <vector>

//! The first columns of a commands.csv row: frame, time, detected, u, v (tag centre, px), range (NaN when not found).
void vpWriteDetectionColumns(std::ostream &csv, int k, double time, bool found, const vpAprilTagDetection &d,
                             const vpFeatureSphereSO3 &s);

//! Per-sequence counters of a recorded-sequence run; write() gives summary.json and the console line.
struct vpRecordedRunSummary
{
  int frames = 0;
  int detections = 0;
  int nanCommands = 0;
  int badFrames = 0; //!< frames that could not be used (missing, unreadable, wrong size): outages
  std::vector<double> detectMs;
  std::vector<double> solveMs;
  bool hasSolver = false; //!< the controller solves an optimisation: solve_ms_median is reported

  //! Counts frame \e f: a frame, a detection when found, a bad frame when not usable, else its detection time.
  void count(const vpRecordedFrame &f);
  //! Writes summary.json (atomically, naming \e program, "complete": true) and prints the console line.
  void write(vpOutputFolder &out, const std::string &program) const;
};

/*!
  Closes commands.csv (an I/O error throws), renames it into place, then writes the summary: last, so that a
  complete summary.json always comes with complete results.
  \exception vpException::badValue when no frame was processed.
*/
void vpFinishRecordedRun(vpOutputFile &csv, vpOutputFolder &folder, const vpRecordedRunSummary &summary,
                         const std::string &program);

#endif
