// Reading episodes.csv back (the inverse of write_episodes_csv in results/tables.h), for
// `vsrun merge`: each row is matched to its episode in the plan's grid and its EpisodeResult is
// rebuilt exactly. Numbers are written in shortest round-trip form, so parsing a row and writing
// it again gives the same bytes.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "episode/episode.h"

namespace vs {

struct EpisodeRow {
  std::int64_t id = 0;    // index in the plan's grid (Episode::id)
  EpisodeResult result;   // outcome, iterations, metrics, wall_us
};

// Parses episodes.csv text. Columns are found by name in the header (further columns may
// follow, docs/ARCHITECTURE.md "Results"). Each row is matched to the episode of `plan` with the same
// (controller, magnitude, depth, sigma_px, trial); its task and seed must equal the plan's.
// Rows come back in file order. Returns false with "<source>:<line>: what is wrong" on the first
// malformed row, unknown episode, mismatched task/seed or repeated episode, and with
// "<source>:<line>: interrupted" when `stop` is set (looked at every 4096 rows).
bool read_episodes_csv(const std::string& text, const std::string& source,
                       const std::vector<Episode>& plan, std::vector<EpisodeRow>* rows,
                       std::string* error, const std::atomic<bool>* stop = nullptr);

}  // namespace vs
