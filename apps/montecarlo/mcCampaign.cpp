/*
 * The definition of a Monte-Carlo campaign. GPL-2.0-or-later.
 */
#include "mcCampaign.h"
#include "mcFlight.h"

#include <visp3/flight/vpQuadrotorControllerFactory.h>

namespace {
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
void parseShard(const std::string &text, mcCampaignOptions &o)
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

} // namespace

void mcBuildCommandLine(CLI::App &app, mcCampaignOptions &o)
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

std::string mcCheckCommandLine(const CLI::App &app, const mcCampaignOptions &o)
{
  if (o.out.empty())
    return "--out needs a folder name";
  if (app.count("--duration") && !(o.duration > 0))
    return "--duration must be > 0, got " + vpNumberText(o.duration);
  for (const std::string &m : o.merge)
    if (!m.empty() && m[0] == '-')
      return "--merge: \"" + m + "\" is an option, not a shard folder (give --merge DIR... last, or --out before it)";
  if (!o.merge.empty())
    for (const char *name : {"--runs", "--seed", "--controller", "--threads", "--duration", "--target-velocity",
                             "--no-disturbances", "--disturbances", "--set"})
      if (app.count(name))
        return std::string("--merge takes the campaign from the shard folders: ") + name + " cannot be given with it";
  try {
    mcCheckSets(o.sets, app.count("--duration") ? o.duration : 0);
  } catch (const vpException &e) {
    return (app.count("--duration") ? "--duration/--set: " : "") + e.getStringMessage();
  }
  if (o.shardCount > o.runs)
    return "--shard " + std::to_string(o.shardIndex) + "/" + std::to_string(o.shardCount) + ": more shards than the " +
           std::to_string(o.runs) + " runs";
  return std::string();
}

void mcCheckSets(const std::vector<std::string> &sets, double duration)
{
  // On every preset a run may fly: the same names, checks and errors as the scenario runner's.
  for (const char *scenario : {"stationary", "moving", "gate"}) {
    vpFlightConfiguration c = vpFlightConfiguration::preset(scenario);
    for (const std::string &kv : sets)
      vpFlightParameters::set(c, kv);
    if (duration > 0) // the scenario runner's check of duration (with the preset's dt)
      vpFlightParameters::set(c, "duration=" + vpNumberText(duration));
    c.validate();
  }
}

vpFlightConfiguration mcCampaignConfiguration(const mcCampaignOptions &o)
{
  vpFlightConfiguration c = vpFlightConfiguration::preset("gate");
  mcApplyCampaignDefaults(c);
  for (const std::string &kv : o.sets)
    vpFlightParameters::set(c, kv);
  return c;
}

mcRunRange mcShardRange(int runs, int index, int count)
{
  if (count <= 0)
    return {0, runs};
  return {static_cast<int>(static_cast<long long>(index - 1) * runs / count),
          static_cast<int>(static_cast<long long>(index) * runs / count)};
}

void mcAddCampaignKeys(vpJson &j, const mcCampaignOptions &o)
{
  j["disturbances"] = o.disturbances == "all";
  j["disturbance_classes"] = o.disturbances;
  j["target_velocity"] = o.shareTargetVelocity ? "shared" : "none";
  if (o.envelope)
    j["envelope"] = true;
  if (!o.sets.empty())
    j["set"] = o.sets;
}

vpJson mcCampaignJson(const mcCampaignOptions &o)
{
  vpJson c;
  c["controller"] = o.controller;
  c["seed"] = o.seed;
  c["runs"] = o.runs;
  c["duration_override_s"] = o.duration;
  mcAddCampaignKeys(c, o);
  return c;
}

mcCampaignOptions mcOptionsOfCampaign(const vpJson &c)
{
  mcCampaignOptions o;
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
