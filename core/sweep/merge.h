// Merging the shards of one sweep (`vsrun SPEC --shard K/N`, sweep/shard.h) back into exactly
// the files an unsharded run writes: results/<name>/{episodes.csv, summary.csv, trajectories/,
// manifest.json, resolved_spec.yaml}. The results are byte-identical to an unsharded run of the
// same spec except the wall times (episodes.csv wall_us, manifest wall_s and timings) and the
// manifest's `threads` (the most any shard used).
//
// merge_shards() only reads; write_merged() puts the files in place in one atomic step, keeping
// shards/ beside them.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "episode/episode.h"
#include "results/manifest.h"
#include "spec/spec.h"

namespace vs {

struct MergedFiles {
  std::string name;          // the spec's name
  std::string spec_sha256;
  int shards = 0;            // N
  std::int64_t episodes = 0;
  // Files to write, relative to results/<name>/: episodes.csv, summary.csv, resolved_spec.yaml
  // (and what the caller adds, expectations.csv).
  std::vector<std::pair<std::string, std::string>> contents;  // relpath, bytes
  // Trajectory files, byte-for-byte copies of the owning shard's file.
  struct Copy {
    std::string relpath, source, sha256;
  };
  std::vector<Copy> copies;
  // The merged folder's manifest, but its `files`: write_merged lists every file it writes.
  Manifest manifest;
  // The spec and every episode's result in grid order, for what the caller adds (the
  // expectations of spec.expect are judged on the whole grid: cli/vsrun/merge.cpp).
  spec::Spec spec;
  std::vector<EpisodeResult> results;
};

// Reads results/<name>/shards/K-of-N/ and checks that they are all the shards of one sweep:
// one N, every K in 1..N exactly once, each shard's manifest (results/manifest.h) naming its own
// K and N and listing every file in its folder with the sha256 that file still has, one spec
// (the same spec_sha256, which is spec_hash of each shard's resolved_spec.yaml and law code),
// one vsrun version, the same tuned gains, each shard holding exactly the episodes and
// trajectories its slice owns. Every file is read as results/file_io.h reads (regular files
// only, never through a link, bounded). Returns false with a message naming the shard and what
// is wrong, or saying "interrupted" when `stop` was set (looked at between files and rows).
bool merge_shards(const std::string& results_folder, MergedFiles* out, std::string* error,
                  const std::atomic<bool>* stop = nullptr);

// Writes `files` into results_folder atomically: everything is staged in a sibling folder
// (with shards/ hard-linked, or copied where links are impossible) which then replaces
// results_folder in one rename(2) exchange. On any error results_folder is left as it was.
// Fails if results_folder already holds merged results (manifest.json) and !force.
bool write_merged(const std::string& results_folder, const MergedFiles& files, bool force,
                  std::string* error);

}  // namespace vs
