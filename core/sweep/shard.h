// Shards: deterministic slices of a sweep's grid, so one sweep can be spread over machines
// (e.g. a Slurm job array) and merged back into exactly the files an unsharded run writes.
// Shard k of n (1-based) owns the episodes whose grid index i has i % n == k - 1: round robin,
// so every shard gets a similar mix of easy and hard cells.
#pragma once

#include <cstdint>
#include <string>

namespace vs {

struct Shard {
  int index = 1;  // k, 1-based
  int count = 1;  // n
  bool owns(std::int64_t episode_index) const { return episode_index % count == index - 1; }
  bool whole() const { return count == 1; }
  std::string folder() const { return std::to_string(index) + "-of-" + std::to_string(count); }
};

// Parses "K/N" (1 <= K <= N) or "slurm" (K, N from SLURM_ARRAY_TASK_ID and
// SLURM_ARRAY_TASK_MIN/MAX or SLURM_ARRAY_TASK_COUNT). Returns false with a message.
bool parse_shard(const std::string& text, Shard* out, std::string* error);

}  // namespace vs
