/*
 * nmpc-montecarlo --merge: the runs.csv and summary.json of a campaign flown in shards. GPL-2.0-or-later.
 */
#ifndef MC_MERGE_H
#define MC_MERGE_H

#include "mcCampaign.h"

/*!
  Reads and checks the shard folders cli.merge (each complete, one shard of one split of one campaign, its runs.csv
  consistent with its shard.json), then writes into cli.out the runs.csv and summary.json of the unsharded campaign
  (identical but for the timing values) and draws its figures unless cli.plot is false. Returns the exit code;
  throws std::runtime_error ("--merge: ...") on a refused shard, before the output folder is touched.
*/
int mcMergeMain(const mcCampaignOptions &cli);

#endif
