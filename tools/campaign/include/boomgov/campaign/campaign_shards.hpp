#pragma once
// A campaign split over shards, processes or MPI ranks (docs/robustness.md "Sharded and MPI
// campaigns"). Site i of a campaign belongs to shard i mod N; every site's draws come from the
// campaign seed and the site's index alone, so a shard computes exactly the rows the whole
// campaign would, and merging the shards gives the unsharded result, row for row.

#include <string>
#include <vector>

#include "boomgov/campaign/campaign.hpp"

namespace boomgov::campaign {

// A shard's result, losslessly (every double to round-trip precision): what `boomgov campaign
// --shard K/N` writes as shard.json beside its maneuvers.csv and summary.json, and what an MPI
// rank sends to rank 0. Format "boomgov-campaign-shard/2" (docs/formats.md).
std::string shard_json(const CampaignResult& result);
// False, with `error` one line "WHERE: FIELD: PROBLEM" (WHERE names the text: its file, or the
// rank that sent it) and `out` as it was, when a field is missing or wrong (docs/api.md "Errors").
bool parse_shard_json(const std::string& text, const std::string& where, CampaignResult& out, std::string& error);

// The campaign the shards are the parts of: the same settings (but the shard), shard indices
// 0..N-1 each exactly once; rows in (site, maneuver) order, counts summed, seconds the longest
// shard's (shards run side by side). False, with `error` one line naming the shards by index
// ("shard 1 of 2 is missing") and `merged` as it was, when the shards do not make one campaign.
bool merge_shards(const std::vector<CampaignResult>& shards, CampaignResult& merged, std::string& error);

}  // namespace boomgov::campaign
