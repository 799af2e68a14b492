#pragma once
// A campaign spread over MPI ranks (`mpirun -n N boomgov campaign --mpi ...`): rank r runs shard
// r of N (campaign_shards.hpp) with its own threads, rank 0 gathers the shards and merges them,
// so the result is the unsharded campaign's, row for row. No MPI type appears here: the library
// behind it is built only where MPI is found (BOOMGOV_HAVE_MPI).

#include "boomgov/campaign/campaign.hpp"

namespace boomgov::campaign {

struct MpiCampaign {
  bool root = false;       // rank 0: holds the merged result and writes the files
  int ranks = 1;
  CampaignResult result;   // merged on rank 0; this rank's shard elsewhere
};

// Initialises and finalises MPI itself. progress is called on rank 0 only, for its own shard.
// Throws std::runtime_error on an MPI failure or when a rank's campaign failed (every rank then
// throws the same message).
MpiCampaign run_campaign_mpi(const CampaignSettings& settings, const CampaignProgress& progress = {});

}  // namespace boomgov::campaign
