/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpFourPointsReport.h
  \brief What the four-point servo examples (servoSimuSphereSO3FourPoints*CamVelocity) write (header only): the
  scenario and the per-run metrics of metrics.json, trajectory.csv, and the console line of a run.
*/
#ifndef VP_FOUR_POINTS_REPORT_H
#define VP_FOUR_POINTS_REPORT_H

#include <visp3/common_app/vpFourPointsServo.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramJson.h>

#include <ostream>
#include <utility>
#include <vector>

//! The scenario of metrics.json: rotation_deg, depth_m, lambda, dt_s, tol, max_iter (10 significant digits).
inline vpJson vpFourPointsScenarioJson(double rotationDeg, double depth, double lambda, double dt, double tol,
                                       int maxIter)
{
  return {{"rotation_deg", vpJsonNumber(rotationDeg, 10)},
          {"depth_m", vpJsonNumber(depth, 10)},
          {"lambda", vpJsonNumber(lambda, 10)},
          {"dt_s", vpJsonNumber(dt, 10)},
          {"tol", vpJsonNumber(tol, 10)},
          {"max_iter", maxIter}};
}

//! The metrics of a run in metrics.json: converged, iterations, final_error, max_retreat_m, min_distance_m.
template <typename Result> vpJson vpFourPointsMetricsJson(const Result &r)
{
  return {{"converged", r.converged},
          {"iterations", r.iterations},
          {"final_error", vpJsonNumber(r.finalError, 10)},
          {"max_retreat_m", vpJsonNumber(r.maxRetreat, 10)},
          {"min_distance_m", vpJsonNumber(r.minDistance, 10)}};
}

//! Writes trajectory.csv into \e folder: the header, then the samples of each (name, run) in order.
inline void
vpFourPointsWriteTrajectory(vpOutputFolder &folder,
                            const std::vector<std::pair<const char *, const std::vector<vpFourPointsSample> *>> &runs)
{
  vpOutputFile f(folder, "trajectory.csv");
  vpFourPointsWriteCsvHeader(f);
  for (const auto &run : runs)
    vpFourPointsWriteCsv(f, run.first, *run.second);
  f.commit();
}

//! The console line of a run, without its end: "name: converged=... iterations=... final_error=... max_retreat_m=...
//! min_distance_m=...".
template <typename Result> std::ostream &vpFourPointsReport(std::ostream &os, const char *name, const Result &r)
{
  return os << name << ": converged=" << (r.converged ? "yes" : "no") << " iterations=" << r.iterations
            << " final_error=" << r.finalError << " max_retreat_m=" << r.maxRetreat
            << " min_distance_m=" << r.minDistance;
}

#endif
