/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <visp3/common_app/vpRecordedRunSummary.h>

#include <visp3/common_app/vpProgramJson.h>
#include <visp3/common_app/vpRunStatistics.h>

#include <iostream>

void vpWriteDetectionColumns(std::ostream &csv, int k, double time, bool found, const vpAprilTagDetection &d,
                             const vpFeatureSphereSO3 &s)
{
  csv << k << "," << vpCsvNumber(time) << "," << (found ? 1 : 0) << "," << vpCsvNumber(found ? d.centre.get_u() : NAN)
      << "," << vpCsvNumber(found ? d.centre.get_v() : NAN) << "," << vpCsvNumber(found ? s.getRange() : NAN);
}

void vpRecordedRunSummary::count(const vpRecordedFrame &f)
{
  ++frames;
  detections += f.found ? 1 : 0;
  if (!f.ok)
    ++badFrames;
  else
    detectMs.push_back(f.detectMs);
}

void vpRecordedRunSummary::write(vpOutputFolder &out, const std::string &program) const
{
  const double rate = frames > 0 ? static_cast<double>(detections) / frames : 0.0;
  vpJson js = vpDetectionSummaryJson(program, frames, detections);
  js["nan_commands"] = nanCommands;
  js["bad_frames"] = badFrames;
  if (hasSolver)
    js["solve_ms_median"] = vpJsonNumber(vpMedian(solveMs), 9);
  js["detect_ms_median"] = vpJsonNumber(vpMedian(detectMs), 9);
  out.writeFile("summary.json", vpJsonText(js));
  std::cout << "frames " << frames << ", detections " << detections << " (rate " << rate << "), nan commands "
            << nanCommands << ", bad frames " << badFrames;
  if (hasSolver)
    std::cout << ", solve " << vpMedian(solveMs) << " ms, detect " << vpMedian(detectMs) << " ms (medians)"
              << std::endl;
  else
    std::cout << ", detect " << vpMedian(detectMs) << " ms (median)" << std::endl;
}

void vpFinishRecordedRun(vpOutputFile &csv, vpOutputFolder &folder, const vpRecordedRunSummary &summary,
                         const std::string &program)
{
  if (summary.frames == 0)
    throw vpException(vpException::badValue, "no frame was processed: no result to report");
  csv.commit();
  summary.write(folder, program);
}
