#include "boomgov/campaign/campaign_mpi.hpp"

#include <mpi.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "boomgov/campaign/campaign_shards.hpp"

namespace boomgov::campaign {
namespace {

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string("MPI: ") + what + ": " + std::string(text, static_cast<std::size_t>(length)));
}

// MPI_Init on construction, MPI_Finalize on every way out.
struct MpiSession {
  MpiSession() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) check(MPI_Init(nullptr, nullptr), "MPI_Init");
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  }
  ~MpiSession() {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) MPI_Finalize();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

}  // namespace

MpiCampaign run_campaign_mpi(const CampaignSettings& settings, const CampaignProgress& progress) {
  const MpiSession session;
  int rank = 0, ranks = 1;
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &ranks), "MPI_Comm_size");

  // Each rank's shard as shard.json text, or its error as "!message": every rank learns of a
  // failure anywhere instead of waiting for a rank that gave up.
  std::string payload;
  try {
    CampaignSettings mine = settings;
    mine.shard_index = rank;
    mine.shard_count = ranks;
    payload = shard_json(run_campaign(mine, rank == 0 ? progress : CampaignProgress{}));
  } catch (const std::exception& e) {
    payload = std::string("!rank ") + std::to_string(rank) + ": " + e.what();
  }

  const int size = static_cast<int>(payload.size());
  std::vector<int> sizes(static_cast<std::size_t>(ranks), 0), offsets(static_cast<std::size_t>(ranks), 0);
  check(MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::string gathered;
  if (rank == 0) {
    long long total = 0;
    for (int r = 0; r < ranks; ++r) {
      offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
      total += sizes[static_cast<std::size_t>(r)];
    }
    if (total > 2'000'000'000LL) {  // MPI counts are int; the other ranks wait in MPI_Gatherv
      std::fprintf(stderr, "boomgov: error: MPI: the shards' results exceed 2 GB: run fewer maneuvers at once\n");
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    gathered.resize(static_cast<std::size_t>(total));
  }
  check(MPI_Gatherv(payload.data(), size, MPI_CHAR, gathered.data(), sizes.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD),
        "MPI_Gatherv");

  MpiCampaign out;
  out.ranks = ranks;
  out.root = rank == 0;
  std::string error;
  if (rank == 0) {
    std::vector<CampaignResult> shards;
    for (int r = 0; r < ranks && error.empty(); ++r) {
      const std::string part = gathered.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]),
                                               static_cast<std::size_t>(sizes[static_cast<std::size_t>(r)]));
      if (!part.empty() && part.front() == '!') error = part.substr(1);
      else {
        try {
          shards.push_back(parse_shard_json(part));
        } catch (const std::exception& e) {
          error = "rank " + std::to_string(r) + " sent a broken shard: " + e.what();
        }
      }
    }
    if (error.empty()) {
      try {
        out.result = merge_shards(shards);
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
  } else if (!payload.empty() && payload.front() == '!') {
    error = payload.substr(1);
  }
  // Rank 0's verdict reaches every rank, so all of them exit alike.
  int failed = error.empty() ? 0 : 1;
  check(MPI_Bcast(&failed, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  if (failed) throw std::runtime_error(error.empty() ? "another rank's campaign failed" : error);
  if (rank != 0) out.result = parse_shard_json(payload);
  return out;
}

}  // namespace boomgov::campaign
