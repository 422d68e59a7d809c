// The results contract (docs/ARCHITECTURE.md, "Results"): episodes.csv, summary.csv and
// trajectory files. Column names and outcome words are read by other tools (vsplot,
// expectations): change them only together with docs/ARCHITECTURE.md.
#pragma once

#include <atomic>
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
// Once `*stop` is set (an interrupt) it stops within a few thousand rows and returns a table cut
// short, which the caller discards.
std::string episodes_csv(const std::vector<Episode>& episodes,
                         const std::vector<EpisodeResult>& results,
                         const std::function<bool(std::int64_t)>& include, int threads,
                         const std::atomic<bool>* stop = nullptr);
// The same, on one thread, to a stream.
void write_episodes_csv(std::ostream& os, const std::vector<Episode>& episodes,
                        const std::vector<EpisodeResult>& results,
                        const std::function<bool(std::int64_t)>& include);

// One row per (controller, task, magnitude, depth, sigma_px) cell: n, success_rate (converged
// or steady, the paper's success), zeroed_rate (converged only), mean_ and std_ of each metric,
// n_<outcome> for each outcome word. Stops between cells once `*stop` is set, as episodes_csv
// does.
void write_summary_csv(std::ostream& os, const std::vector<Episode>& episodes,
                       const std::vector<EpisodeResult>& results,
                       const std::function<bool(std::int64_t)>& include,
                       const std::atomic<bool>* stop = nullptr);

// trajectories/<controller>_<task>_<magnitude>_<depth>_<sigma>_<trial>.csv
std::string trajectory_filename(const Episode& ep);
void write_trajectory_csv(std::ostream& os, const Trajectory& t);
// The parts write_trajectory_csv writes, for a trajectory streamed to its file row by row: the
// header line for `points` target points and `joints` joint angles (those of its first row;
// kNumPoints and 0 without rows), and one row appended to `out`.
std::string trajectory_header(int points, int joints);
void append_trajectory_row(std::string* out, const TrajectoryRow& r);

}  // namespace vs
