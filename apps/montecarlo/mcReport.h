/*
 * The report of a Monte-Carlo campaign: runs.csv, summary.json, shard.json and the figures. GPL-2.0-or-later.
 */
#ifndef MC_REPORT_H
#define MC_REPORT_H

#include "mcCampaign.h"
#include "mcFlight.h"

#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramJson.h>

#include <string>
#include <vector>

//! The version of shard.json this program writes and merges.
constexpr int mcShardFormat = 2;

//! \e v with 6 significant digits (the progress line).
std::string mcFormat(double v);

//! The columns of runs.csv: the run's parameters (mcRunParameters), then its results (mcRunResult).
std::vector<std::string> mcCsvColumns();
//! The header line of runs.csv.
std::string mcCsvHeader();
//! The runs.csv line of run \e p with result \e r.
std::string mcCsvRow(const mcRunParameters &p, const mcRunResult &r);

//! Writes runs.csv into \e folder: its header, then \e rows (in run order).
void mcWriteRuns(vpOutputFolder &folder, const std::vector<std::string> &rows);

/*!
  summary.json of the campaign \e o from the results \e R of its runs and the compute time \e wall [s] (a shard adds
  "shard" and "campaign_runs"); numbers with 6 significant digits. solve_ms_* are over all steps of all runs
  (nearest rank); solve_failures and steps_without_measurement are summed over the runs that did not crash.
*/
void mcWriteSummary(vpOutputFolder &folder, const mcCampaignOptions &o, const std::vector<mcRunResult> &R, double wall);

/*!
  shard.json: the campaign (mcCampaignJson()), the shard (index, count, its runs [first_run, end_run)), and the exact
  per-run values the summary is computed from (full double precision, every solve time), so that the merged summary
  is the unsharded one.
*/
vpJson mcShardJson(const mcCampaignOptions &o, const mcRunRange &range, const std::vector<mcRunResult> &R, double wall);

/*!
  Prints summary.json, draws the figures unless --no-plot (tools/plot_montecarlo.py, and tools/plot_envelope.py for
  --envelope) and finishes \e folder; returns the exit code (a failed plot fails the run).
*/
int mcPlotAndFinish(vpOutputFolder &folder, const mcCampaignOptions &o);

#endif
