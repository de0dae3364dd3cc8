/*
 * nmpc-montecarlo: K randomised flights (scenario, start, target path, camera noise, dropouts, latency, truth-model
 * mismatch) with the NMPC or the classical IBVS baseline; writes summary.json, runs.csv and a figure.
 * GPL-2.0-or-later.
 *
 * Usage: nmpc-montecarlo --runs K --seed S --controller nmpc|ibvs --out DIR [--threads T] [--duration D]
 *                        [--target-velocity shared|none] [--no-disturbances | --disturbances LIST] [--no-plot]
 *                        [--shard I/N]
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
#include "mcFlight.h"

#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramJson.h>
#include <visp3/common_app/vpProgramSpawn.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/nmpc/vpServoNMPC.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <stdlib.h>

namespace {
struct Options
{
  int runs = 200;
  std::uint64_t seed = 1;
  std::string controller = "nmpc";
  std::string out = "montecarlo";
  unsigned int threads = std::max(1u, std::thread::hardware_concurrency());
  double duration = 0; // scenario default
  bool plot = true;
  bool shareTargetVelocity = false;
  std::string disturbances = "all"; //!< disturbance classes kept (mcRunParameters::keepDisturbances())
  std::vector<std::string> sets; //!< --set name=value, applied to every run's preset before the sampled values
  int shardIndex = 0;            //!< 1-based; 0: the whole campaign
  int shardCount = 0;
  std::vector<std::string> merge; //!< shard folders to merge (merge mode)
};

//! The controller settings every run of the campaign flies (the library's, the campaign's time cap, the --set values).
vpFlightConfiguration campaignConfiguration(const Options &o)
{
  vpFlightConfiguration c = vpFlightConfiguration::preset("gate");
  mcApplyCampaignDefaults(c);
  for (const std::string &kv : o.sets)
    vpFlightParameters::set(c, kv);
  return c;
}

const char *footerText()
{
  return "Sharding: --shard I/N (1 <= I <= N <= runs) flies runs floor((I-1) K / N) .. floor(I K / N) - 1 of the\n"
         "K-run campaign and writes them with shard.json; every run's draw depends on (seed, run index) only, so\n"
         "nmpc-montecarlo --merge DIR_1 ... DIR_N --out DIR writes the runs.csv and summary.json of the unsharded\n"
         "campaign (timings aside). --merge refuses shards of different campaigns, missing or duplicate shards or\n"
         "runs, and folders that are incomplete.\n"
         "Output folder DIR: created if needed; an existing one must be empty or hold only a previous run of this\n"
         "program (summary.json, runs.csv, shard.json, *.png), whose files are deleted first; anything else is\n"
         "refused. runs.csv then summary.json are written under temporary names and renamed when complete; until the\n"
         "run (plot included) has finished, DIR holds INCOMPLETE. A run that fails in a folder it created removes it.";
}

//! "I/N" -> (I, N), 1 <= I <= N <= 1000000.
void parseShard(const std::string &text, Options &o)
{
  const size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw CLI::ValidationError("--shard expects I/N (e.g. 2/4), got \"" + text + "\"");
  try {
    o.shardCount = static_cast<int>(vpParseInteger("--shard (N of I/N)", text.substr(slash + 1), 1, 1000000));
    o.shardIndex = static_cast<int>(vpParseInteger("--shard (I of I/N)", text.substr(0, slash), 1, o.shardCount));
  } catch (const vpException &e) {
    throw CLI::ValidationError(e.getStringMessage());
  }
}

void buildCommandLine(CLI::App &app, Options &o)
{
  app.footer(footerText());
  vpAddIntegerOption(app, "--runs", o.runs, 1, 1000000, "number of randomised flights K");
  vpAddIntegerOption(app, "--seed", o.seed, 0, 2147483647LL, "campaign seed S");
  app.add_option("--controller", o.controller, "controller (default nmpc)")
      ->check(CLI::IsMember({"nmpc", "ibvs"}).description(""))
      ->type_name("nmpc|ibvs");
  app.add_option("--out", o.out, "output folder (default montecarlo)")->type_name("DIR");
  vpAddIntegerOption(app, "--threads", o.threads, 1, 256, "worker threads (results do not depend on it)");
  vpAddNumberOption(app, "--duration", o.duration, 0, 3600, "flight duration [s] instead of the scenario's");
  app.add_option_function<std::string>(
         "--target-velocity", [&o](const std::string &v) { o.shareTargetVelocity = v == "shared"; },
         "whether the observation of a moving target carries its true velocity (default none)")
      ->check(CLI::IsMember({"shared", "none"}).description(""))
      ->type_name("shared|none");
  CLI::Option *noDist = app.add_flag_callback(
      "--no-disturbances", [&o]() { o.disturbances = "none"; },
      "no camera noise, dropouts, latency or model mismatch (same scenarios, starts and target paths)");
  app.add_option_function<std::string>(
         "--disturbances",
         [&o](const std::string &v) {
           try {
             mcRunParameters::checkDisturbanceClasses(v);
           } catch (const vpException &e) {
             throw CLI::ValidationError(e.getStringMessage());
           }
           o.disturbances = v;
         },
         "disturbance classes kept: all (default), none, or a comma-separated subset of noise (pixel and range "
         "noise), dropout, latency, mismatch (truth mass, thrust, drag)")
      ->type_name("LIST")
      ->excludes(noDist);
  app.add_option(
         "--set", o.sets,
         "set a scenario or controller parameter of every run (repeatable; the names of tutorial-nmpc-quadrotor "
         "-h); the sampled parameters of runs.csv override it")
      ->type_name("name=value")
      ->expected(1)
      ->take_all();
  CLI::Option *shard = app.add_option_function<std::string>(
                              "--shard", [&o](const std::string &v) { parseShard(v, o); },
                              "fly only shard I of N of the campaign (see below)")
                           ->type_name("I/N");
  CLI::Option *merge = app.add_option("--merge", o.merge,
                                      "merge the shard folders DIR... of one campaign into --out (the campaign "
                                      "options come from the shards)")
                           ->type_name("DIR...")
                           ->expected(1, 1000000);
  merge->excludes(shard);
  app.add_flag_callback(
      "--no-plot", [&o]() { o.plot = false; }, "do not draw success_vs_noise.png");
}

double percentile(std::vector<double> v, double p)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const size_t rank = static_cast<size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)]; // nearest rank
}

std::string fmt(double v)
{
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

std::string csvHeader()
{
  std::vector<std::string> cols = mcRunParameters::csvColumns();
  for (const std::string &c : mcRunResult::csvColumns())
    cols.push_back(c);
  std::string h;
  for (size_t i = 0; i < cols.size(); ++i)
    h += (i ? "," : "") + cols[i];
  return h;
}

std::string csvRow(const mcRunParameters &p, const mcRunResult &r)
{
  std::vector<std::string> v = p.csvValues();
  for (const std::string &s : r.csvValues())
    v.push_back(s);
  std::string row;
  for (size_t i = 0; i < v.size(); ++i)
    row += (i ? "," : "") + v[i];
  return row;
}

void writeLines(const std::string &path, const std::string &header, const std::vector<std::string> &rows)
{
  std::ofstream f(path);
  if (!f)
    throw std::runtime_error("cannot write " + path);
  f << header << "\n";
  for (const std::string &r : rows)
    f << r << "\n";
  if (!f)
    throw std::runtime_error("cannot write " + path);
}

//! The runs [first, end) of the campaign that shard I/N flies (all of them without --shard).
struct RunRange
{
  int first = 0, end = 0;
};

RunRange shardRange(int runs, int index, int count)
{
  if (count <= 0)
    return {0, runs};
  return {static_cast<int>(static_cast<long long>(index - 1) * runs / count),
          static_cast<int>(static_cast<long long>(index) * runs / count)};
}

//! What makes two shards parts of the same campaign: every option that changes a run's result.
vpJson campaignJson(const Options &o)
{
  vpJson c;
  c["controller"] = o.controller;
  c["seed"] = o.seed;
  c["runs"] = o.runs;
  c["duration_override_s"] = o.duration;
  c["disturbances"] = o.disturbances == "all";
  c["disturbance_classes"] = o.disturbances;
  c["target_velocity"] = o.shareTargetVelocity ? "shared" : "none";
  if (!o.sets.empty())
    c["set"] = o.sets;
  return c;
}

Options optionsOfCampaign(const vpJson &c)
{
  Options o;
  o.controller = c.at("controller").get<std::string>();
  o.seed = c.at("seed").get<std::uint64_t>();
  o.runs = c.at("runs").get<int>();
  o.duration = c.at("duration_override_s").get<double>();
  o.disturbances = c.contains("disturbance_classes")  ? c.at("disturbance_classes").get<std::string>()
                   : c.at("disturbances").get<bool>() ? "all"
                                                      : "none";
  o.shareTargetVelocity = c.at("target_velocity").get<std::string>() == "shared";
  if (c.contains("set"))
    o.sets = c.at("set").get<std::vector<std::string>>();
  return o;
}

/*!
  summary.json: the same keys as always (a shard adds "shard" and "campaign_runs"); numbers with the 6 significant
  digits of earlier versions. solve_ms_* are over all steps of all runs (nearest rank).
*/
void writeSummary(const std::string &path, const Options &o, const std::vector<mcRunResult> &R, double wall)
{
  int crashes = 0, nan = 0, success = 0, collisions = 0, exceptions = 0, flown = 0, fallbacks = 0;
  double visMin = 1.0, visSum = 0.0, rangeMin = 1e300;
  std::vector<double> ms;
  for (const mcRunResult &r : R) {
    if (r.crashed) {
      ++crashes;
      continue;
    }
    ++flown;
    nan += r.nanCommands;
    exceptions += r.controllerExceptions;
    fallbacks += r.solverFallbacks;
    success += r.success() ? 1 : 0;
    collisions += r.collision() ? 1 : 0;
    visMin = std::min(visMin, r.visibleFraction);
    visSum += r.visibleFraction;
    rangeMin = std::min(rangeMin, r.minRange);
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
  const vpFlightConfiguration nmpcFlown = campaignConfiguration(o); // the effective values, --set included
  j["nmpc_time_cap_s"] = vpJsonNumber(nmpcFlown.controllers.nmpc.task.maxSolveTime);
  j["nmpc_solver"] = vpFlightParameters::get(nmpcFlown, "nmpc_solver");
  j["nmpc_horizon"] = nmpcFlown.controllers.nmpc.task.horizon;
  j["solver_fallbacks"] = fallbacks;
  j["disturbances"] = o.disturbances == "all";
  j["disturbance_classes"] = o.disturbances;
  j["target_velocity"] = o.shareTargetVelocity ? "shared" : "none";
  if (!o.sets.empty())
    j["set"] = o.sets;
  j["threads"] = o.threads;
  j["wall_s"] = vpJsonNumber(wall);
  if (o.shardCount > 0) {
    j["shard"] = std::to_string(o.shardIndex) + "/" + std::to_string(o.shardCount);
    j["campaign_runs"] = o.runs;
  }
  vpWriteJsonFile(path, j);
}

/*!
  shard.json: the campaign (campaignJson), the shard (index, count, its runs [first_run, end_run)), and the exact
  per-run values the summary is computed from (full double precision, every solve time), so that the merged summary
  is the unsharded one.
*/
vpJson shardJson(const Options &o, const RunRange &range, const std::vector<mcRunResult> &R, double wall)
{
  vpJson j;
  j["program"] = "nmpc-montecarlo";
  j["format"] = 1;
  j["campaign"] = campaignJson(o);
  j["shard"] = {{"index", o.shardIndex}, {"count", o.shardCount}, {"first_run", range.first}, {"end_run", range.end}};
  j["threads"] = o.threads;
  j["wall_s"] = wall;
  vpJson runs = vpJson::array();
  for (size_t k = 0; k < R.size(); ++k) {
    const mcRunResult &r = R[k];
    runs.push_back({{"run", range.first + static_cast<int>(k)},
                    {"crashed", r.crashed},
                    {"nan_commands", r.nanCommands},
                    {"controller_exceptions", r.controllerExceptions},
                    {"solver_fallbacks", r.solverFallbacks},
                    {"visible_fraction", r.visibleFraction},
                    {"range_error_mean_m", r.rangeErrorMean},
                    {"min_range_m", r.minRange},
                    {"solve_ms", r.solveMs}});
  }
  j["results"] = std::move(runs);
  return j;
}

const std::vector<std::string> &outputFiles()
{
  static const std::vector<std::string> f = {"summary.json", "runs.csv", "shard.json", "*.png"};
  return f;
}

// ---------------------------------------------------------------------------------------------------------------
// Merging shard folders

struct Shard
{
  std::string dir;
  vpJson campaign;
  int index = 0, count = 0;
  RunRange range;
  unsigned int threads = 1;
  double wall = 0;
  std::vector<std::string> rows; //!< runs.csv without its header, in run order
  std::vector<mcRunResult> results;
};

[[noreturn]] void mergeError(const std::string &msg)
{
  throw std::runtime_error("--merge: " + msg);
}

Shard readShard(const std::string &dir)
{
  Shard s;
  s.dir = dir;
  if (!vpIoTools::checkDirectory(dir))
    mergeError(dir + ": not a folder");
  const std::string marker = dir + "/" + vpOutputFolder::incompleteMarker();
  if (vpIoTools::checkFilename(marker)) {
    std::ifstream m(marker);
    std::string why;
    std::getline(m, why);
    mergeError(dir + ": incomplete shard folder (it holds INCOMPLETE: the shard has not finished or failed" +
               (why.empty() ? std::string(")") : ": " + why + ")"));
  }
  const std::string shardFile = dir + "/shard.json";
  if (!vpIoTools::checkFilename(shardFile))
    mergeError(dir + ": not a shard folder (no shard.json; shards are written by nmpc-montecarlo --shard I/N)");
  for (const char *name : {"runs.csv", "summary.json"})
    if (!vpIoTools::checkFilename(dir + "/" + name))
      mergeError(dir + ": incomplete shard folder (no " + name + ")");
  try {
    const vpJson j = vpReadJsonFile(shardFile);
    if (j.at("program") != "nmpc-montecarlo" || j.at("format") != 1)
      mergeError(shardFile + ": not a shard.json of this version of nmpc-montecarlo");
    s.campaign = j.at("campaign");
    optionsOfCampaign(s.campaign); // all keys present, right types
    const vpJson &sh = j.at("shard");
    s.index = sh.at("index").get<int>();
    s.count = sh.at("count").get<int>();
    s.range = {sh.at("first_run").get<int>(), sh.at("end_run").get<int>()};
    const int runs = s.campaign.at("runs").get<int>();
    const RunRange want = shardRange(runs, s.index, s.count);
    if (s.count < 1 || s.index < 1 || s.index > s.count || s.count > runs || s.range.first != want.first ||
        s.range.end != want.end)
      mergeError(shardFile + ": shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + " of " +
                 std::to_string(runs) + " runs cannot hold runs " + std::to_string(s.range.first) + ".." +
                 std::to_string(s.range.end - 1));
    s.threads = j.at("threads").get<unsigned int>();
    s.wall = j.at("wall_s").get<double>();
    const vpJson &res = j.at("results");
    const size_t n = static_cast<size_t>(s.range.end - s.range.first);
    if (!res.is_array() || res.size() != n)
      mergeError(shardFile + ": " + std::to_string(res.size()) + " results, expected " + std::to_string(n) + " (runs " +
                 std::to_string(s.range.first) + ".." + std::to_string(s.range.end - 1) + ")");
    for (size_t k = 0; k < n; ++k) {
      const vpJson &e = res[k];
      const int run = e.at("run").get<int>();
      if (run != s.range.first + static_cast<int>(k))
        mergeError(shardFile + ": result " + std::to_string(k) + " is run " + std::to_string(run) + ", expected run " +
                   std::to_string(s.range.first + static_cast<int>(k)) + " (missing or duplicate run)");
      mcRunResult r;
      r.crashed = e.at("crashed").get<bool>();
      r.nanCommands = e.at("nan_commands").get<int>();
      r.controllerExceptions = e.at("controller_exceptions").get<int>();
      r.solverFallbacks = e.at("solver_fallbacks").get<int>();
      r.visibleFraction = e.at("visible_fraction").get<double>();
      r.rangeErrorMean = e.at("range_error_mean_m").get<double>();
      r.minRange = e.at("min_range_m").get<double>();
      r.solveMs = e.at("solve_ms").get<std::vector<double>>();
      s.results.push_back(std::move(r));
    }
  } catch (const nlohmann::json::exception &e) {
    mergeError(shardFile + ": " + e.what());
  } catch (const vpException &e) {
    mergeError(e.getStringMessage());
  }
  std::ifstream csv(dir + "/runs.csv");
  std::string line;
  if (!std::getline(csv, line) || line != csvHeader())
    mergeError(dir + "/runs.csv: not the header of this version of nmpc-montecarlo");
  while (std::getline(csv, line)) {
    const int want = s.range.first + static_cast<int>(s.rows.size());
    const std::string run = line.substr(0, line.find(','));
    if (run != std::to_string(want))
      mergeError(dir + "/runs.csv: row " + std::to_string(s.rows.size() + 1) + " is run " + run + ", expected run " +
                 std::to_string(want) + " (missing or duplicate run)");
    s.rows.push_back(line);
  }
  if (s.rows.size() != s.results.size())
    mergeError(dir + "/runs.csv: " + std::to_string(s.rows.size()) + " runs, shard.json has " +
               std::to_string(s.results.size()) + " (runs " + std::to_string(s.range.first) + ".." +
               std::to_string(s.range.end - 1) + ")");
  return s;
}

//! The keys of two campaign descriptions that differ, as "key a vs b".
std::string campaignDifference(const vpJson &a, const vpJson &b)
{
  std::string d;
  for (auto it = a.begin(); it != a.end(); ++it)
    if (!b.contains(it.key()) || b.at(it.key()) != it.value())
      d += (d.empty() ? "" : ", ") + it.key() + " " + it.value().dump() + " vs " +
           (b.contains(it.key()) ? b.at(it.key()).dump() : std::string("(none)"));
  return d;
}

std::string canonicalPath(const std::string &p)
{
  char buf[PATH_MAX];
  return realpath(p.c_str(), buf) ? std::string(buf) : p;
}

//! Reads and checks the shard folders; returns them in shard order, complete and of one campaign.
std::vector<Shard> readShards(const std::vector<std::string> &dirs, const std::string &out)
{
  std::vector<Shard> shards;
  for (const std::string &d : dirs) {
    if (vpIoTools::checkDirectory(out) && canonicalPath(d) == canonicalPath(out))
      mergeError("the output folder " + out + " is one of the shard folders");
    shards.push_back(readShard(d));
  }
  const Shard &a = shards.front();
  std::vector<const Shard *> byIndex(static_cast<size_t>(a.count) + 1, nullptr);
  for (const Shard &s : shards) {
    const std::string diff = campaignDifference(a.campaign, s.campaign);
    if (!diff.empty())
      mergeError(s.dir + " is a shard of another campaign than " + a.dir + ": " + diff);
    if (s.count != a.count)
      mergeError(s.dir + " is shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + ", " + a.dir +
                 " is shard " + std::to_string(a.index) + "/" + std::to_string(a.count) +
                 " (a campaign is merged from the shards of one split)");
    const Shard *&slot = byIndex[static_cast<size_t>(s.index)];
    if (slot)
      mergeError("shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + " is given twice: " + slot->dir +
                 " and " + s.dir);
    slot = &s;
  }
  std::string missing;
  for (int i = 1; i <= a.count; ++i)
    if (!byIndex[static_cast<size_t>(i)])
      missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(a.count);
  if (!missing.empty())
    mergeError("missing shard(s) " + missing + " of the campaign in " + a.dir);
  std::vector<Shard> ordered;
  for (int i = 1; i <= a.count; ++i)
    ordered.push_back(*byIndex[static_cast<size_t>(i)]);
  return ordered;
}

int plotAndFinish(vpOutputFolder &folder, const Options &o)
{
  std::ifstream s(o.out + "/summary.json");
  std::cout << s.rdbuf();
  if (o.plot) {
    // No shell: the output folder reaches the script as one argument, whatever characters it holds.
    const std::vector<std::string> cmd = {"/usr/bin/python3", vpProgramScriptPath("plot_montecarlo.py"), o.out};
    const int rc = vpSpawnAndWait(cmd);
    if (rc != 0) {
      std::cerr << "error: plotting failed with status " << rc << " (" << vpQuoteCommandLine(cmd) << ")\n";
      folder.fail("plotting failed");
      return vpExitFailure;
    }
  }
  folder.finish();
  return vpExitSuccess;
}

int mergeMain(const Options &cli)
{
  const std::vector<Shard> shards = readShards(cli.merge, cli.out); // before the output folder is touched
  Options o = optionsOfCampaign(shards.front().campaign);
  o.out = cli.out;
  o.plot = cli.plot;
  o.threads = 0;
  double wall = 0; // total compute time of the shards
  std::vector<std::string> rows;
  std::vector<mcRunResult> R;
  for (const Shard &s : shards) {
    o.threads = std::max(o.threads, s.threads);
    wall += s.wall;
    rows.insert(rows.end(), s.rows.begin(), s.rows.end());
    R.insert(R.end(), s.results.begin(), s.results.end());
  }
  vpOutputFolder folder(o.out, "nmpc-montecarlo", outputFiles());
  try {
    folder.prepare();
    writeLines(folder.partialPath("runs.csv"), csvHeader(), rows);
    folder.commit("runs.csv");
    writeSummary(folder.partialPath("summary.json"), o, R, wall);
    folder.commit("summary.json");
    std::cerr << "[nmpc-montecarlo] merged " << shards.size() << " shards, " << R.size() << " runs into " << o.out
              << "\n";
    return plotAndFinish(folder, o);
  } catch (const std::exception &e) {
    folder.fail(e.what());
    throw;
  }
}

int campaignMain(const Options &o)
{
  const RunRange range = shardRange(o.runs, o.shardIndex, o.shardCount);
  const int n = range.end - range.first;
  const std::string label =
      o.controller + (o.shardCount > 0
                          ? " shard " + std::to_string(o.shardIndex) + "/" + std::to_string(o.shardCount) + " (runs " +
                                std::to_string(range.first) + ".." + std::to_string(range.end - 1) + ")"
                          : std::string());
  vpOutputFolder folder(o.out, "nmpc-montecarlo", outputFiles());
  try {
    folder.prepare();
    {
      vpServoNMPC allocatorTuning;
    } // applies the NMPC's process-wide allocator tuning once, before the threads
    std::vector<mcRunParameters> P(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
      mcRunParameters &p = P[static_cast<size_t>(k)];
      p = mcRunParameters::sample(o.seed, range.first + k, o.duration); // depends on (seed, run index) only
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
                  << " successes, " << crashes << " crashes, " << fmt(el) << " s elapsed, ETA "
                  << fmt(el / done * (n - done)) << " s   " << std::flush;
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
      rows.push_back(csvRow(P[k], R[k]));
    writeLines(folder.partialPath("runs.csv"), csvHeader(), rows);
    folder.commit("runs.csv");
    if (o.shardCount > 0) {
      vpWriteJsonFile(folder.partialPath("shard.json"), shardJson(o, range, R, wall));
      folder.commit("shard.json");
    }
    writeSummary(folder.partialPath("summary.json"), o, R, wall); // last: the summary of complete results
    folder.commit("summary.json");
    for (const mcRunResult &r : R)
      if (r.crashed)
        std::cerr << "crash: " << r.error << "\n";
    return plotAndFinish(folder, o);
  } catch (const std::exception &e) {
    folder.fail(e.what());
    throw;
  }
}
} // namespace

int main(int argc, char **argv)
{
  Options o;
  CLI::App app{"nmpc-montecarlo: K randomised flights (scenario, start, target path, camera noise, dropouts, "
               "latency, truth-model mismatch) with the NMPC or the IBVS baseline; writes summary.json, runs.csv "
               "and success_vs_noise.png.",
               "nmpc-montecarlo"};
  buildCommandLine(app, o);
  if (argc < 2) { // a 200-run campaign needs to be asked for: no arguments prints the usage
    std::cerr << app.help();
    return vpReportUsageError(app, "no arguments");
  }
  if (const int rc = vpParseCommandLine(app, argc, argv); rc >= 0)
    return rc;
  if (o.out.empty())
    return vpReportUsageError(app, "--out needs a folder name");
  if (app.count("--duration") && !(o.duration > 0))
    return vpReportUsageError(app, "--duration must be > 0, got " + fmt(o.duration));
  if (!o.merge.empty())
    for (const char *name :
         {"--runs", "--seed", "--controller", "--threads", "--duration", "--target-velocity", "--no-disturbances",
          "--disturbances", "--set"})
      if (app.count(name))
        return vpReportUsageError(app, std::string("--merge takes the campaign from the shard folders: ") + name +
                                           " cannot be given with it");
  // --set together, on every preset a run may fly: the same names, checks and errors as the scenario runner's.
  try {
    for (const char *scenario : {"stationary", "moving", "gate"}) {
      vpFlightConfiguration c = vpFlightConfiguration::preset(scenario);
      for (const std::string &kv : o.sets)
        vpFlightParameters::set(c, kv);
      c.validate();
    }
  } catch (const vpException &e) {
    return vpReportUsageError(app, e.getStringMessage());
  }
  if (o.shardCount > o.runs)
    return vpReportUsageError(app, "--shard " + std::to_string(o.shardIndex) + "/" + std::to_string(o.shardCount) +
                                       ": more shards than the " + std::to_string(o.runs) + " runs");
  try {
    return o.merge.empty() ? campaignMain(o) : mergeMain(o);
  } catch (const vpException &e) {
    std::cerr << "error: " << e.getStringMessage() << "\n";
  } catch (const std::exception &e) {
    std::cerr << "error: " << e.what() << "\n";
  }
  return vpExitFailure;
}
