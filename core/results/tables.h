// The results contract (docs/ARCHITECTURE.md, "Results"): episodes.csv, summary.csv and
// trajectory files. Column names and outcome words are read by other tools (vsplot,
// expectations): change them only together with docs/ARCHITECTURE.md.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "episode/episode.h"
#include "episode/trajectory.h"

namespace vs {

// The episodes.csv header: the identification columns, the outcome, then one column per metric
// of episode/metrics.csv in table order.
const std::string& episodes_header();

// Formats a double the same way everywhere (shortest round-trip form), so files are
// byte-identical for identical numbers.
std::string fmt(double v);

// One metric of `r` as episodes.csv writes it: fmt() for reals, decimal digits for counts.
std::string format_metric(const EpisodeResult& r, const MetricInfo& m);

// episodes.csv: one CSV row per episode for which `include(index)` is true, in grid order,
// formatted on `threads` threads (the same bytes on any number; `include` is called from them).
std::string episodes_csv(const std::vector<Episode>& episodes,
                         const std::vector<EpisodeResult>& results,
                         const std::function<bool(std::int64_t)>& include, int threads);
// The same, on one thread, to a stream.
void write_episodes_csv(std::ostream& os, const std::vector<Episode>& episodes,
                        const std::vector<EpisodeResult>& results,
                        const std::function<bool(std::int64_t)>& include);

// One row per (controller, task, magnitude, depth, sigma_px) cell: n, success_rate (converged
// or steady, the paper's success), zeroed_rate (converged only), mean_ and std_ of each metric,
// n_<outcome> for each outcome word.
void write_summary_csv(std::ostream& os, const std::vector<Episode>& episodes,
                       const std::vector<EpisodeResult>& results,
                       const std::function<bool(std::int64_t)>& include);

// trajectories/<controller>_<task>_<magnitude>_<depth>_<sigma>_<trial>.csv
std::string trajectory_filename(const Episode& ep);
void write_trajectory_csv(std::ostream& os, const Trajectory& t);

}  // namespace vs
