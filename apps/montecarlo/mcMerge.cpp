/*
 * Merging the shard folders of a Monte-Carlo campaign: every shard checked (complete, of one campaign, its runs.csv
 * consistent with its shard.json), then the runs.csv and summary.json of the unsharded campaign. GPL-2.0-or-later.
 */
#include "mcMerge.h"
#include "mcReport.h"

#include <visp3/common_app/vpInputFile.h>
#include <visp3/common_app/vpOutputFolder.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/flight/vpQuadrotorControllerFactory.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

namespace {
struct Shard
{
  std::string dir;
  vpJson campaign;
  int index = 0, count = 0;
  mcRunRange range;
  unsigned int threads = 1;
  double wall = 0;
  std::vector<std::string> rows; //!< runs.csv without its header, in run order
  std::vector<mcRunResult> results;
};

//! A shard that cannot be merged is a bad input: exit 2 (vpInputRefused).
[[noreturn]] void mergeError(const std::string &msg)
{
  throw vpInputRefused("--merge: " + msg);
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
  try {
    const mcCampaignOptions o = mcOptionsOfCampaign(c); // all keys present, right types
    mcRunParameters::checkDisturbanceClasses(o.disturbances);
    mcCheckSets(o.sets, 0);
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
  const std::vector<std::string> cols = mcCsvColumns();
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
                       name == "controller_exceptions" || name == "solve_failures" ||
                       name == "steps_without_measurement" || name == "solver_fallbacks" || name == "latency_steps";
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
  if ((value("crashed") != 0) != r.crashed || value("nan_commands") != r.metrics.nanCommands ||
      value("controller_exceptions") != r.controllerExceptions || value("solve_failures") != r.solveFailures ||
      value("steps_without_measurement") != r.stepsWithoutMeasurement ||
      (!r.crashed && std::fabs(value("visible_fraction") - r.metrics.visibleFraction) > 1e-5))
    mergeError(at + ": crashed, nan_commands, controller_exceptions, solve_failures, steps_without_measurement or "
                    "visible_fraction differ from shard.json");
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
    if (!j.is_object() || j.value("program", std::string()) != "nmpc-montecarlo" ||
        j.value("format", 0) != mcShardFormat)
      mergeError(shardFile + ": not a shard.json of this version of nmpc-montecarlo");
    s.campaign = j.at("campaign");
    checkCampaign(s.campaign, shardFile);
    const vpJson &sh = j.at("shard");
    const int runs = s.campaign.at("runs").get<int>();
    s.count = static_cast<int>(shardNumber(sh, "count", 1, runs, true, shardFile + " shard"));
    s.index = static_cast<int>(shardNumber(sh, "index", 1, s.count, true, shardFile + " shard"));
    s.range = {static_cast<int>(shardNumber(sh, "first_run", 0, runs, true, shardFile + " shard")),
               static_cast<int>(shardNumber(sh, "end_run", 0, runs, true, shardFile + " shard"))};
    const mcRunRange want = mcShardRange(runs, s.index, s.count);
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
      r.metrics.nanCommands = static_cast<int>(shardNumber(e, "nan_commands", 0, 1e9, true, where));
      r.controllerExceptions = static_cast<int>(shardNumber(e, "controller_exceptions", 0, 1e9, true, where));
      r.solverFallbacks = static_cast<int>(shardNumber(e, "solver_fallbacks", 0, 1e9, true, where));
      r.solveFailures = static_cast<int>(shardNumber(e, "solve_failures", 0, 1e9, true, where));
      r.stepsWithoutMeasurement = static_cast<int>(shardNumber(e, "steps_without_measurement", 0, 1e9, true, where));
      r.metrics.visibleFraction = shardNumber(e, "visible_fraction", 0, 1, false, where);
      // NaN (null) only for a crashed run, which the summary does not use.
      auto optional = [&](const char *key, double lo, double hi) {
        return r.crashed && e.contains(key) && e.at(key).is_null() ? NAN : shardNumber(e, key, lo, hi, false, where);
      };
      r.metrics.rangeErrorMean = optional("range_error_mean_m", 0, 1e9);
      r.metrics.minRange = optional("min_range_m", 0, 1e300);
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
  if (!std::getline(csv, line) || line != mcCsvHeader())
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
} // namespace

int mcMergeMain(const mcCampaignOptions &cli)
{
  // Before the output folder is touched; a shard that cannot be read is a bad input too (exit 2).
  const std::vector<Shard> shards = vpReadInput([&] { return readShards(cli.merge, cli.out); });
  mcCampaignOptions o = mcOptionsOfCampaign(shards.front().campaign);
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
    mcWriteRuns(folder, rows);
    mcWriteSummary(folder, o, R, wall);
    std::cerr << "[nmpc-montecarlo] merged " << shards.size() << " shards, " << R.size() << " runs into " << o.out
              << "\n";
    return mcPlotAndFinish(folder, o);
  } catch (const std::exception &e) {
    folder.fail(e.what());
    throw;
  }
}
