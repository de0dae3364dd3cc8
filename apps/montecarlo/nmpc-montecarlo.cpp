/*
 * nmpc-montecarlo: K randomised flights (scenario, start, target path, camera noise, dropouts, latency, truth-model
 * mismatch) with the NMPC or a baseline (ibvs, ibvs-est, follow); writes summary.json, runs.csv and a figure.
 * GPL-2.0-or-later.
 *
 * Usage: nmpc-montecarlo --runs K --seed S --controller nmpc|ibvs|ibvs-est|follow --out DIR [--threads T]
 *                        [--duration D] [--target-velocity shared|none] [--no-disturbances | --disturbances LIST]
 *                        [--no-plot] [--shard I/N]
 *        nmpc-montecarlo --merge DIR_1 ... DIR_N --out DIR [--no-plot]
 * --target-velocity: whether the observation of a moving target carries its true velocity (default none: both
 * controllers estimate the target's motion from the measurements; with shared the NMPC holds the true velocity
 * constant over its horizon, the IBVS baseline ignores it).
 * --no-disturbances: same scenarios, starts and target paths, but no camera noise, dropouts, latency or model
 * mismatch (separates what the controller cannot do at all from what the disturbances cost); --disturbances LIST
 * keeps only some classes (noise, dropout, latency, mismatch), to attribute the failures to each.
 * --set name=value (repeatable): a scenario or controller parameter of every run, the names of the scenario runner's
 * --set (e.g. --set constraint=distance --set r_min=0.8, --set nmpc_horizon=40); the sampled parameters of runs.csv
 * override it. The campaign's NMPC wall-time cap is 1000 s unless --set nmpc_time_cap gives one: only the iteration
 * cap bounds the work, which keeps the results independent of machine load and thread count (0.04 is the real-time
 * configuration of the library).
 * Each run's parameters and camera noise come from (S, run index) only, and the outputs are written in run order:
 * the files are identical for any thread count (except the timing columns).
 * --shard I/N flies only runs floor((I-1) K / N) .. floor(I K / N) - 1 and adds shard.json (campaign, shard, exact
 * per-run values); --merge checks that the N shard folders are complete parts of one campaign and writes the runs.csv
 * and summary.json of the unsharded campaign (identical but for the timing values).
 */
#include "mcCampaign.h"
#include "mcFlight.h"
#include "mcMerge.h"
#include "mcReport.h"

#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramJson.h>
#include <visp3/nmpc/vpServoNMPC.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {
//! Flies the runs of the campaign (or of its shard) \e o on its worker threads and writes the report.
int campaignMain(const mcCampaignOptions &o)
{
  const mcRunRange range = mcShardRange(o.runs, o.shardIndex, o.shardCount);
  const int n = range.end - range.first;
  const std::string label =
      o.controller + (o.shardCount > 0
                          ? " shard " + std::to_string(o.shardIndex) + "/" + std::to_string(o.shardCount) + " (runs " +
                                std::to_string(range.first) + ".." + std::to_string(range.end - 1) + ")"
                          : std::string());
  vpOutputFolder folder(o.out, "nmpc-montecarlo");
  try {
    folder.prepare();
    {
      vpServoNMPC allocatorTuning;
    } // applies the NMPC's process-wide allocator tuning once, before the threads
    std::vector<mcRunParameters> P(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
      mcRunParameters &p = P[static_cast<size_t>(k)];
      // Depends on (seed, run index) only.
      p = o.envelope ? mcRunParameters::sampleEnvelope(o.seed, range.first + k, o.duration)
                     : mcRunParameters::sample(o.seed, range.first + k, o.duration);
      p.shareTargetVelocity = o.shareTargetVelocity;
      p.sets = o.sets;
      p.keepDisturbances(o.disturbances);
    }
    std::vector<mcRunResult> R(P.size());

    std::atomic<int> next{0};
    std::mutex progressMutex;
    int done = 0, crashes = 0, successes = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto worker = [&]() {
      for (int k = next++; k < n; k = next++) {
        R[static_cast<size_t>(k)] = mcFly(P[static_cast<size_t>(k)], o.controller);
        std::lock_guard<std::mutex> lock(progressMutex);
        ++done;
        crashes += R[static_cast<size_t>(k)].crashed ? 1 : 0;
        successes += R[static_cast<size_t>(k)].success() ? 1 : 0;
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::cerr << "\r[nmpc-montecarlo] " << label << " " << done << "/" << n << " runs, " << successes
                  << " successes, " << crashes << " crashes, " << mcFormat(el) << " s elapsed, ETA "
                  << mcFormat(el / done * (n - done)) << " s   " << std::flush;
      }
    };
    const unsigned int nt = std::min<unsigned int>(o.threads, static_cast<unsigned int>(n));
    std::vector<std::thread> pool;
    for (unsigned int i = 0; i < nt; ++i)
      pool.emplace_back(worker);
    for (std::thread &t : pool)
      t.join();
    std::cerr << "\n";
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    std::vector<std::string> rows;
    for (size_t k = 0; k < P.size(); ++k)
      rows.push_back(mcCsvRow(P[k], R[k]));
    mcWriteRuns(folder, rows);
    if (o.shardCount > 0)
      folder.writeFile("shard.json", vpJsonText(mcShardJson(o, range, R, wall)));
    mcWriteSummary(folder, o, R, wall); // last: the summary of complete results
    for (const mcRunResult &r : R)
      if (r.crashed)
        std::cerr << "crash: " << r.error << "\n";
    return mcPlotAndFinish(folder, o);
  } catch (const std::exception &e) {
    folder.fail(e.what());
    throw;
  }
}
} // namespace

int main(int argc, char **argv)
{
  mcCampaignOptions o;
  CLI::App app{"nmpc-montecarlo: K randomised flights (scenario, start, target path, camera noise, dropouts, "
               "latency, truth-model mismatch) with the NMPC or the IBVS baseline; writes summary.json, runs.csv "
               "and success_vs_noise.png.",
               "nmpc-montecarlo"};
  mcBuildCommandLine(app, o);
  if (argc < 2) { // a 200-run campaign needs to be asked for: no arguments prints the usage
    std::cerr << app.help();
    return vpReportUsageError(app, "no arguments");
  }
  if (const int rc = vpParseCommandLine(app, argc, argv); rc >= 0)
    return rc;
  if (const std::string error = mcCheckCommandLine(app, o); !error.empty())
    return vpReportUsageError(app, error);
  try {
    return o.merge.empty() ? campaignMain(o) : mcMergeMain(o);
  } catch (const std::exception &e) {
    return vpReportRunError(e);
  }
}
