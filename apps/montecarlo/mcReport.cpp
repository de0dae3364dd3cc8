/*
 * The report of a Monte-Carlo campaign. GPL-2.0-or-later.
 */
#include "mcReport.h"

#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/common_app/vpInputFile.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramSpawn.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

namespace {
double percentile(std::vector<double> v, double p)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const size_t rank = static_cast<size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)]; // nearest rank
}

} // namespace

std::string mcFormat(double v)
{
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

std::vector<std::string> mcCsvColumns()
{
  std::vector<std::string> cols = mcRunParameters::csvColumns();
  for (const std::string &c : mcRunResult::csvColumns())
    cols.push_back(c);
  return cols;
}

std::string mcCsvHeader()
{
  const std::vector<std::string> cols = mcCsvColumns();
  std::string h;
  for (size_t i = 0; i < cols.size(); ++i)
    h += (i ? "," : "") + cols[i];
  return h;
}

std::string mcCsvRow(const mcRunParameters &p, const mcRunResult &r)
{
  std::vector<std::string> v = p.csvValues();
  for (const std::string &s : r.csvValues())
    v.push_back(s);
  std::string row;
  for (size_t i = 0; i < v.size(); ++i)
    row += (i ? "," : "") + v[i];
  return row;
}

void mcWriteRuns(vpOutputFolder &folder, const std::vector<std::string> &rows)
{
  vpOutputFile f(folder, "runs.csv");
  f << mcCsvHeader() << "\n";
  for (const std::string &r : rows)
    f << r << "\n";
  f.commit();
}

void mcWriteSummary(vpOutputFolder &folder, const mcCampaignOptions &o, const std::vector<mcRunResult> &R, double wall)
{
  int crashes = 0, nan = 0, success = 0, collisions = 0, exceptions = 0, flown = 0, fallbacks = 0, solveFailures = 0,
      unmeasured = 0;
  double visMin = 1.0, visSum = 0.0, rangeMin = 1e300;
  std::vector<double> ms;
  for (const mcRunResult &r : R) {
    if (r.crashed) {
      ++crashes;
      continue;
    }
    ++flown;
    nan += r.metrics.nanCommands;
    exceptions += r.controllerExceptions;
    fallbacks += r.solverFallbacks;
    solveFailures += r.solveFailures;
    unmeasured += r.stepsWithoutMeasurement;
    success += r.success() ? 1 : 0;
    collisions += r.collision() ? 1 : 0;
    visMin = std::min(visMin, r.metrics.visibleFraction);
    visSum += r.metrics.visibleFraction;
    rangeMin = std::min(rangeMin, r.metrics.minRange);
    ms.insert(ms.end(), r.solveMs.begin(), r.solveMs.end());
  }
  vpJson j;
  j["controller"] = o.controller;
  j["seed"] = o.seed;
  j["runs"] = R.size();
  j["crashes"] = crashes;
  j["nan_commands"] = nan;
  j["controller_exceptions"] = exceptions;
  j["success_rate"] = vpJsonNumber(R.empty() ? 0.0 : static_cast<double>(success) / R.size());
  j["visible_fraction_min"] = vpJsonNumber(flown ? visMin : 0.0);
  j["visible_fraction_mean"] = vpJsonNumber(flown ? visSum / flown : 0.0);
  j["min_range_m_min"] = vpJsonNumber(flown ? rangeMin : 0.0);
  j["collisions"] = collisions;
  j["solve_ms_p50"] = vpJsonNumber(percentile(ms, 0.5));
  j["solve_ms_p99"] = vpJsonNumber(percentile(ms, 0.99));
  j["solve_ms_max"] = vpJsonNumber(ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()));
  j["duration_override_s"] = vpJsonNumber(o.duration);
  const vpFlightConfiguration nmpcFlown = mcCampaignConfiguration(o); // the effective values, --set included
  j["nmpc_time_cap_s"] = vpJsonNumber(nmpcFlown.controllers.nmpc.task.maxSolveTime);
  j["nmpc_solver"] = vpFlightParameters::get(nmpcFlown, "nmpc_solver");
  j["nmpc_horizon"] = nmpcFlown.controllers.nmpc.task.horizon;
  j["solver_fallbacks"] = fallbacks;
  j["solve_failures"] = solveFailures;
  j["steps_without_measurement"] = unmeasured;
  mcAddCampaignKeys(j, o);
  j["threads"] = o.threads;
  j["wall_s"] = vpJsonNumber(wall);
  if (o.shardCount > 0) {
    j["shard"] = std::to_string(o.shardIndex) + "/" + std::to_string(o.shardCount);
    j["campaign_runs"] = o.runs;
  }
  folder.writeFile("summary.json", vpJsonText(j));
}

vpJson mcShardJson(const mcCampaignOptions &o, const mcRunRange &range, const std::vector<mcRunResult> &R, double wall)
{
  vpJson j;
  j["program"] = "nmpc-montecarlo";
  j["format"] = mcShardFormat;
  j["campaign"] = mcCampaignJson(o);
  j["shard"] = {{"index", o.shardIndex}, {"count", o.shardCount}, {"first_run", range.first}, {"end_run", range.end}};
  j["threads"] = o.threads;
  j["wall_s"] = wall;
  vpJson runs = vpJson::array();
  for (size_t k = 0; k < R.size(); ++k) {
    const mcRunResult &r = R[k];
    runs.push_back({{"run", range.first + static_cast<int>(k)},
                    {"crashed", r.crashed},
                    {"nan_commands", r.metrics.nanCommands},
                    {"controller_exceptions", r.controllerExceptions},
                    {"solver_fallbacks", r.solverFallbacks},
                    {"solve_failures", r.solveFailures},
                    {"steps_without_measurement", r.stepsWithoutMeasurement},
                    {"visible_fraction", r.metrics.visibleFraction},
                    {"range_error_mean_m", r.metrics.rangeErrorMean},
                    {"min_range_m", r.metrics.minRange},
                    {"solve_ms", r.solveMs}});
  }
  j["results"] = std::move(runs);
  return j;
}

int mcPlotAndFinish(vpOutputFolder &folder, const mcCampaignOptions &o)
{
  std::cout << vpReadInputFile(folder.path("summary.json")) << std::flush; // a closed stdout is no failure
  std::cout.clear();
  if (o.plot) {
    if (!vpPlotIntoFolder(folder, "plot_montecarlo.py", {"success_vs_noise.png"}))
      return vpExitFailure;
    if (o.envelope && !vpPlotIntoFolder(folder, "plot_envelope.py", {"envelope_heatmap.png", "envelope_success.png"}))
      return vpExitFailure;
  }
  folder.finish();
  return vpExitSuccess;
}
