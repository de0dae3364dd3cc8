/*
 * The definition of a Monte-Carlo campaign: its options and command line, the runs a shard flies, the controller
 * settings of every run, and the description that tells two shards of one campaign. GPL-2.0-or-later.
 */
#ifndef MC_CAMPAIGN_H
#define MC_CAMPAIGN_H

#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/common_app/vpProgramCli.h>
#include <visp3/common_app/vpProgramJson.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

//! The options of nmpc-montecarlo: the campaign, its shard, and how it is flown and reported.
struct mcCampaignOptions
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

//! Declares the options of nmpc-montecarlo on \e app, written into \e o when parsed.
void mcBuildCommandLine(CLI::App &app, mcCampaignOptions &o);

/*!
  The checks of the parsed command line that involve several options (--merge without campaign options, --set and
  --duration on every preset a run may fly, at most one shard per run): an empty string when \e o is valid, else
  the message of the usage error.
*/
std::string mcCheckCommandLine(const CLI::App &app, const mcCampaignOptions &o);

/*!
  Applies the --set values \e sets and, when \e duration > 0, the flight duration to every preset a run may fly
  (stationary, moving, gate) and validates them: the names, checks and errors of the scenario runner.
  \exception vpException naming the bad value.
*/
void mcCheckSets(const std::vector<std::string> &sets, double duration);

//! The controller settings every run of the campaign flies (the library's, the campaign's time cap, the --set values).
vpFlightConfiguration mcCampaignConfiguration(const mcCampaignOptions &o);

//! The runs [first, end) of the campaign that shard I/N flies (all of them without --shard).
struct mcRunRange
{
  int first = 0, end = 0;
};

//! The runs of shard \e index of \e count of a campaign of \e runs runs (all of them when \e count <= 0).
mcRunRange mcShardRange(int runs, int index, int count);

//! Adds the disturbance, target-velocity, envelope and --set keys of the campaign \e o to \e j.
void mcAddCampaignKeys(vpJson &j, const mcCampaignOptions &o);

//! What makes two shards parts of the same campaign: every option that changes a run's result.
vpJson mcCampaignJson(const mcCampaignOptions &o);

//! The options of the campaign \e c (mcCampaignJson()); throws nlohmann::json::exception on a missing key or type.
mcCampaignOptions mcOptionsOfCampaign(const vpJson &c);

#endif
