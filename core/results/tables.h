// The results contract (DESIGN.md "Results"): episodes.csv, summary.csv and trajectory files.
// Column names and outcome words are read by other tools (vsplot, expectations): change them
// only together with DESIGN.md.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "episode/episode.h"
#include "sweep/sweep.h"

namespace vs {

// The metrics of section 3.2 (+ the noise-free final error), in column order.
struct MetricDef {
  const char* name;
  double (*get)(const EpisodeResult&);
};
const std::vector<MetricDef>& metric_defs();

extern const char* const kEpisodesHeader;

// Formats a double the same way everywhere (shortest round-trip form), so files are
// byte-identical for identical numbers.
std::string fmt(double v);

// Writes one CSV row per episode for which `include(index)` is true, in grid order.
void write_episodes_csv(std::ostream& os, const std::vector<Episode>& episodes,
                        const std::vector<EpisodeResult>& results,
                        const std::function<bool(std::int64_t)>& include);

// One row per (controller, task, magnitude, depth, sigma_px) cell: n, success_rate, mean_ and
// std_ of each metric, n_<outcome> for each outcome word.
void write_summary_csv(std::ostream& os, const std::vector<Episode>& episodes,
                       const std::vector<EpisodeResult>& results,
                       const std::function<bool(std::int64_t)>& include);

// trajectories/<controller>_<task>_<magnitude>_<depth>_<sigma>_<trial>.csv
std::string trajectory_filename(const Episode& ep);
void write_trajectory_csv(std::ostream& os, const Trajectory& t);

}  // namespace vs
