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
#include "mcFlight.h"

#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/common_app/vpInputFile.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramJson.h>
#include <visp3/common_app/vpProgramSpawn.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/flight/vpQuadrotorControllerFactory.h>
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
#include <sys/stat.h>
#include <unistd.h>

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
  bool envelope = false;            //!< the operating-envelope sweep (mcRunParameters::sampleEnvelope())
  std::string disturbances = "all"; //!< disturbance classes kept (mcRunParameters::keepDisturbances())
  std::vector<std::string> sets;    //!< --set name=value, applied to every run's preset before the sampled values
  int shardIndex = 0;               //!< 1-based; 0: the whole campaign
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
  app.add_option("--controller", o.controller,
                 "controller (default nmpc; ibvs-est and follow: the baselines of doc/baselines.md)")
      ->check(CLI::IsMember(vpQuadrotorControllerFactory::names()).description(""))
      ->type_name("nmpc|ibvs|ibvs-est|follow");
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
      "--envelope", [&o]() { o.envelope = true; },
      "operating-envelope sweep: run i flies cell i mod 36 of target acceleration (gate along the line of sight, S "
      "path across it; 1 .. 6 m/s^2) x relative range noise (0, 0.04, 0.08), the other disturbances at their "
      "campaign distributions; draws envelope_heatmap.png and envelope_success.png (tools/plot_envelope.py)");
  app.add_flag_callback(
      "--no-plot", [&o]() { o.plot = false; }, "do not draw the figures");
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

void writeLines(vpOutputFolder &folder, const std::string &name, const std::string &header,
                const std::vector<std::string> &rows)
{
  vpOutputFile f(folder, name);
  f << header << "\n";
  for (const std::string &r : rows)
    f << r << "\n";
  f.commit();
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
  if (o.envelope)
    c["envelope"] = true;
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
  o.envelope = c.contains("envelope") && c.at("envelope").get<bool>();
  if (c.contains("set"))
    o.sets = c.at("set").get<std::vector<std::string>>();
  return o;
}

/*!
  summary.json: the same keys as always (a shard adds "shard" and "campaign_runs"); numbers with the 6 significant
  digits of earlier versions. solve_ms_* are over all steps of all runs (nearest rank).
*/
void writeSummary(vpOutputFolder &folder, const Options &o, const std::vector<mcRunResult> &R, double wall)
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
  if (o.envelope)
    j["envelope"] = true;
  if (!o.sets.empty())
    j["set"] = o.sets;
  j["threads"] = o.threads;
  j["wall_s"] = vpJsonNumber(wall);
  if (o.shardCount > 0) {
    j["shard"] = std::to_string(o.shardIndex) + "/" + std::to_string(o.shardCount);
    j["campaign_runs"] = o.runs;
  }
  folder.writeFile("summary.json", vpJsonText(j));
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

//! Value \e key of the JSON object \e j as a number in [lo, hi] (an integer when \e integer), else a merge error
//! naming the file and the field.
double shardNumber(const vpJson &j, const std::string &key, double lo, double hi, bool integer,
                   const std::string &where)
{
  if (!j.is_object() || !j.contains(key))
    mergeError(where + ": missing field \"" + key + "\"");
  const vpJson &v = j.at(key);
  const double x = v.is_number() ? v.get<double>() : NAN;
  if (!std::isfinite(x) || x < lo || x > hi || (integer && x != std::floor(x)))
    mergeError(where + ": field \"" + key + "\" = " + v.dump() + " is not " + (integer ? "an integer" : "a number") +
               " in [" + vpNumberText(lo) + ", " + vpNumberText(hi) + "]");
  return x;
}

//! The campaign of a shard, every value checked as the command line checks it.
void checkCampaign(const vpJson &c, const std::string &where)
{
  if (!c.is_object())
    mergeError(where + ": \"campaign\" is not an object");
  const std::string controller = c.value("controller", std::string());
  const std::vector<std::string> names = vpQuadrotorControllerFactory::names();
  if (std::find(names.begin(), names.end(), controller) == names.end())
    mergeError(where + ": campaign field \"controller\" must be one of nmpc, ibvs, ibvs-est, follow");
  shardNumber(c, "seed", 0, 2147483647.0, true, where + " campaign");
  shardNumber(c, "runs", 1, 1000000, true, where + " campaign");
  shardNumber(c, "duration_override_s", 0, 3600, false, where + " campaign");
  Options o;
  try {
    o = optionsOfCampaign(c); // all keys present, right types
    mcRunParameters::checkDisturbanceClasses(o.disturbances);
    for (const char *scenario : {"stationary", "moving", "gate"}) {
      vpFlightConfiguration f = vpFlightConfiguration::preset(scenario);
      for (const std::string &kv : o.sets)
        vpFlightParameters::set(f, kv);
      f.validate();
    }
  } catch (const nlohmann::json::exception &e) {
    mergeError(where + ": campaign: " + e.what());
  } catch (const vpException &e) {
    mergeError(where + ": campaign: " + e.getStringMessage());
  }
  const std::string tv = c.at("target_velocity").get<std::string>();
  if (tv != "shared" && tv != "none")
    mergeError(where + ": campaign field \"target_velocity\" must be \"shared\" or \"none\"");
}

//! Row \e line of a shard's runs.csv (line number \e lineNo): the header's column count, numbers where numbers are
//! written (finite, or NaN only in the results of a crashed run), fractions in [0, 1], counts >= 0, and the values
//! the summary is computed from equal to those of shard.json.
void checkRunRow(const std::string &line, const std::string &file, size_t lineNo, const mcRunResult &r)
{
  const std::vector<std::string> cols = [] {
    std::vector<std::string> c = mcRunParameters::csvColumns();
    for (const std::string &x : mcRunResult::csvColumns())
      c.push_back(x);
    return c;
  }();
  std::vector<std::string> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos)
      break;
    start = comma + 1;
  }
  const std::string at = file + " line " + std::to_string(lineNo);
  if (cells.size() != cols.size())
    mergeError(at + ": " + std::to_string(cells.size()) + " cells, the header has " + std::to_string(cols.size()));
  const size_t nParams = mcRunParameters::csvColumns().size();
  const bool crashed = cells[nParams] == "1";
  for (size_t i = 0; i < cells.size(); ++i) {
    const std::string &name = cols[i], &cell = cells[i];
    if (name == "error")
      continue; // free text (no comma: written with ';')
    if (name == "scenario") {
      if (cell != "stationary" && cell != "moving" && cell != "gate" && cell != "experiment")
        mergeError(at + ": field scenario is \"" + cell + "\", not a scenario");
      continue;
    }
    double x = NAN;
    if (!vpStrictNumber(cell, x) || std::isinf(x) || (std::isnan(x) && (i < nParams || !crashed)))
      mergeError(at + ": field " + name + " is \"" + cell + "\", not a finite number");
    const bool flag = name == "crashed" || name == "success" || name == "collision";
    const bool count = name == "run" || name == "camera_seed" || name == "steps" || name == "nan_commands" ||
                       name == "controller_exceptions" || name == "solve_failures" || name == "solver_fallbacks" ||
                       name == "latency_steps";
    const bool fraction = name == "visible_fraction" || name == "in_bound_fraction" || name == "dropout";
    if ((flag && x != 0 && x != 1) || (count && !(x >= 0 && x == std::floor(x) && x <= 1e9)) ||
        (fraction && !std::isnan(x) && !(x >= 0 && x <= 1)))
      mergeError(at + ": field " + name + " = " + cell + " is out of range (" +
                 (flag    ? "0 or 1"
                  : count ? "an integer >= 0"
                          : "a fraction in [0, 1]") +
                 ")");
  }
  auto value = [&](const std::string &name) {
    double x = NAN;
    vpStrictNumber(cells[static_cast<size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin())], x);
    return x;
  };
  if ((value("crashed") != 0) != r.crashed || value("nan_commands") != r.nanCommands ||
      value("controller_exceptions") != r.controllerExceptions ||
      (!r.crashed && std::fabs(value("visible_fraction") - r.visibleFraction) > 1e-5))
    mergeError(at + ": crashed, nan_commands, controller_exceptions or visible_fraction differ from shard.json");
}

Shard readShard(const std::string &dir)
{
  Shard s;
  s.dir = dir;
  if (!vpIoTools::checkDirectory(dir))
    mergeError(dir + ": not a folder");
  const std::string marker = dir + "/" + vpOutputFolder::incompleteMarker();
  struct stat st;
  if (lstat(marker.c_str(), &st) == 0) {
    std::string why;
    try {
      why = vpReadInputFile(marker, 65536);
      why = why.substr(0, why.find('\n'));
    } catch (const vpException &) {
    }
    mergeError(dir + ": incomplete shard folder (it holds INCOMPLETE: the shard has not finished or failed" +
               (why.empty() ? std::string(")") : ": " + why + ")"));
  }
  const std::string shardFile = dir + "/shard.json";
  // Existence only: what the entries are (a regular file, not a FIFO or a device) is checked when they are read.
  if (access(shardFile.c_str(), F_OK) != 0)
    mergeError(dir + ": not a shard folder (no shard.json; shards are written by nmpc-montecarlo --shard I/N)");
  for (const char *name : {"runs.csv", "summary.json"})
    if (access((dir + "/" + name).c_str(), F_OK) != 0)
      mergeError(dir + ": incomplete shard folder (no " + name + ")");
  try {
    const vpJson j = vpReadJsonFile(shardFile);
    if (!j.is_object() || j.value("program", std::string()) != "nmpc-montecarlo" || j.value("format", 0) != 1)
      mergeError(shardFile + ": not a shard.json of this version of nmpc-montecarlo");
    s.campaign = j.at("campaign");
    checkCampaign(s.campaign, shardFile);
    const vpJson &sh = j.at("shard");
    const int runs = s.campaign.at("runs").get<int>();
    s.count = static_cast<int>(shardNumber(sh, "count", 1, runs, true, shardFile + " shard"));
    s.index = static_cast<int>(shardNumber(sh, "index", 1, s.count, true, shardFile + " shard"));
    s.range = {static_cast<int>(shardNumber(sh, "first_run", 0, runs, true, shardFile + " shard")),
               static_cast<int>(shardNumber(sh, "end_run", 0, runs, true, shardFile + " shard"))};
    const RunRange want = shardRange(runs, s.index, s.count);
    if (s.range.first != want.first || s.range.end != want.end)
      mergeError(shardFile + ": shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + " of " +
                 std::to_string(runs) + " runs cannot hold runs " + std::to_string(s.range.first) + ".." +
                 std::to_string(s.range.end - 1));
    s.threads = static_cast<unsigned int>(shardNumber(j, "threads", 1, 256, true, shardFile));
    s.wall = shardNumber(j, "wall_s", 0, 1e9, false, shardFile);
    const vpJson &res = j.at("results");
    const size_t n = static_cast<size_t>(s.range.end - s.range.first);
    if (!res.is_array() || res.size() != n)
      mergeError(shardFile + ": " + std::to_string(res.size()) + " results, expected " + std::to_string(n) + " (runs " +
                 std::to_string(s.range.first) + ".." + std::to_string(s.range.end - 1) + ")");
    for (size_t k = 0; k < n; ++k) {
      const vpJson &e = res[k];
      const std::string where = shardFile + " results[" + std::to_string(k) + "]";
      const int run = static_cast<int>(shardNumber(e, "run", 0, runs, true, where));
      if (run != s.range.first + static_cast<int>(k))
        mergeError(shardFile + ": result " + std::to_string(k) + " is run " + std::to_string(run) + ", expected run " +
                   std::to_string(s.range.first + static_cast<int>(k)) + " (missing or duplicate run)");
      mcRunResult r;
      if (!e.at("crashed").is_boolean())
        mergeError(where + ": field \"crashed\" is not true or false");
      r.crashed = e.at("crashed").get<bool>();
      r.nanCommands = static_cast<int>(shardNumber(e, "nan_commands", 0, 1e9, true, where));
      r.controllerExceptions = static_cast<int>(shardNumber(e, "controller_exceptions", 0, 1e9, true, where));
      r.solverFallbacks = static_cast<int>(shardNumber(e, "solver_fallbacks", 0, 1e9, true, where));
      r.visibleFraction = shardNumber(e, "visible_fraction", 0, 1, false, where);
      // NaN (null) only for a crashed run, which the summary does not use.
      auto optional = [&](const char *key, double lo, double hi) {
        return r.crashed && e.contains(key) && e.at(key).is_null() ? NAN : shardNumber(e, key, lo, hi, false, where);
      };
      r.rangeErrorMean = optional("range_error_mean_m", 0, 1e9);
      r.minRange = optional("min_range_m", 0, 1e300);
      const vpJson &ms = e.at("solve_ms");
      if (!ms.is_array() || ms.size() > 10000000)
        mergeError(where + ": field \"solve_ms\" is not an array of at most 1e7 times");
      r.solveMs.reserve(ms.size());
      for (const vpJson &t : ms) {
        const double x = t.is_number() ? t.get<double>() : NAN;
        if (!std::isfinite(x) || x < 0 || x > 1e9)
          mergeError(where + ": field \"solve_ms\" holds " + t.dump() + ", not a time >= 0 [ms]");
        r.solveMs.push_back(x);
      }
      s.results.push_back(std::move(r));
    }
  } catch (const nlohmann::json::exception &e) {
    mergeError(shardFile + ": " + e.what());
  } catch (const vpException &e) {
    mergeError(e.getStringMessage());
  }
  const std::string csvFile = dir + "/runs.csv";
  std::istringstream csv(vpReadInputFile(csvFile));
  std::string line;
  if (!std::getline(csv, line) || line != csvHeader())
    mergeError(csvFile + ": not the header of this version of nmpc-montecarlo");
  size_t lineNo = 1;
  while (std::getline(csv, line)) {
    ++lineNo;
    const int want = s.range.first + static_cast<int>(s.rows.size());
    const std::string run = line.substr(0, line.find(','));
    if (run != std::to_string(want))
      mergeError(csvFile + " line " + std::to_string(lineNo) + ": row " + std::to_string(s.rows.size() + 1) +
                 " is run " + run + ", expected run " + std::to_string(want) + " (missing or duplicate run)");
    if (s.rows.size() >= s.results.size())
      mergeError(csvFile + " line " + std::to_string(lineNo) + ": more runs than shard.json's " +
                 std::to_string(s.results.size()));
    checkRunRow(line, csvFile, lineNo, s.results[s.rows.size()]);
    s.rows.push_back(line);
  }
  if (s.rows.size() != s.results.size())
    mergeError(csvFile + ": " + std::to_string(s.rows.size()) + " runs, shard.json has " +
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
  std::cout << vpReadInputFile(folder.path("summary.json")) << std::flush; // a closed stdout is no failure
  std::cout.clear();
  if (o.plot) {
    // No shell: the output folder reaches the script as one argument, whatever characters it holds.
    folder.expectFiles({"success_vs_noise.png"}); // what plot_montecarlo.py writes
    const std::vector<std::string> cmd = {"/usr/bin/python3", vpProgramScriptPath("plot_montecarlo.py"),
                                          folder.getResolvedDirectory()};
    const int rc = vpSpawnAndWait(cmd);
    if (rc != 0) {
      std::cerr << "error: plotting failed with status " << rc << " (" << vpQuoteCommandLine(cmd) << ")\n";
      folder.fail("plotting failed");
      return vpExitFailure;
    }
    if (o.envelope) {
      folder.expectFiles({"envelope_heatmap.png", "envelope_success.png"}); // what plot_envelope.py writes
      const std::vector<std::string> env = {"/usr/bin/python3", vpProgramScriptPath("plot_envelope.py"),
                                            folder.getResolvedDirectory()};
      const int rcEnv = vpSpawnAndWait(env);
      if (rcEnv != 0) {
        std::cerr << "error: plotting failed with status " << rcEnv << " (" << vpQuoteCommandLine(env) << ")\n";
        folder.fail("plotting failed");
        return vpExitFailure;
      }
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
  vpOutputFolder folder(o.out, "nmpc-montecarlo");
  try {
    folder.prepare();
    writeLines(folder, "runs.csv", csvHeader(), rows);
    writeSummary(folder, o, R, wall);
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
    writeLines(folder, "runs.csv", csvHeader(), rows);
    if (o.shardCount > 0)
      folder.writeFile("shard.json", vpJsonText(shardJson(o, range, R, wall)));
    writeSummary(folder, o, R, wall); // last: the summary of complete results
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
    return vpReportUsageError(app, "--duration must be > 0, got " + vpNumberText(o.duration));
  for (const std::string &m : o.merge)
    if (!m.empty() && m[0] == '-')
      return vpReportUsageError(app, "--merge: \"" + m +
                                         "\" is an option, not a shard folder (give --merge DIR... "
                                         "last, or --out before it)");
  if (!o.merge.empty())
    for (const char *name : {"--runs", "--seed", "--controller", "--threads", "--duration", "--target-velocity",
                             "--no-disturbances", "--disturbances", "--set"})
      if (app.count(name))
        return vpReportUsageError(app, std::string("--merge takes the campaign from the shard folders: ") + name +
                                           " cannot be given with it");
  // --set together, on every preset a run may fly: the same names, checks and errors as the scenario runner's.
  try {
    for (const char *scenario : {"stationary", "moving", "gate"}) {
      vpFlightConfiguration c = vpFlightConfiguration::preset(scenario);
      for (const std::string &kv : o.sets)
        vpFlightParameters::set(c, kv);
      if (app.count("--duration")) // the scenario runner's check of duration (with the preset's dt)
        vpFlightParameters::set(c, "duration=" + vpNumberText(o.duration));
      c.validate();
    }
  } catch (const vpException &e) {
    return vpReportUsageError(app, (app.count("--duration") ? "--duration/--set: " : "") + e.getStringMessage());
  }
  if (o.shardCount > o.runs)
    return vpReportUsageError(app, "--shard " + std::to_string(o.shardIndex) + "/" + std::to_string(o.shardCount) +
                                       ": more shards than the " + std::to_string(o.runs) + " runs");
  try {
    return o.merge.empty() ? campaignMain(o) : mergeMain(o);
  } catch (const std::exception &e) {
    return vpReportRunError(e);
  }
}
