// Two control laws compared episode by episode: each episode of law A is paired with the
// episode of law B in the same grid cell (task, magnitude, depth, sigma) and trial, which has
// the same seed, so both met the same noise draws. Per cell: the difference (B - A) in success
// rate and in the mean of every metric, and on noisy cells the paired tests
// (compare/paired_tests.h). Grids that do not pair one to one are refused.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "compare/paired_tests.h"

namespace vs {

// An episodes.csv as text columns (the results contract, docs/SPEC.md "Results").
struct EpisodeTable {
  std::string source;                         // for messages, e.g. "results/a/episodes.csv"
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

// Parses episodes.csv text; false with "source:line: what is wrong" on a malformed table, or
// "source:line: interrupted" when `stop` is set (looked at every 4096 lines).
bool parse_episode_table(const std::string& text, const std::string& source, EpisodeTable* out,
                         std::string* error, const std::atomic<bool>* stop = nullptr);

// The controllers of a table, in order of appearance.
std::vector<std::string> table_controllers(const EpisodeTable& t);

struct MetricDifference {
  std::string metric;      // a column of episodes.csv: iterations, final_error_px, ...
  double mean_a = 0, mean_b = 0;
};

struct CellComparison {
  std::string task, depth;
  double magnitude = 0, sigma_px = 0;
  int n = 0;                         // paired episodes (trials)
  double success_a = 0, success_b = 0;  // success rates (converged or steady)
  std::vector<MetricDifference> metrics;  // iterations first, then the table's metrics
  // Noisy cells only (sigma_px > 0; noise-free trials repeat one episode):
  bool tested = false;
  int a_only = 0, b_only = 0;        // discordant pairs: only A / only B succeeded
  double mcnemar_p = 1;
  SignedRank iterations_test;        // Wilcoxon on iterations, B - A
};

struct Comparison {
  std::string label_a, label_b;      // "folder:controller"
  std::vector<CellComparison> cells;  // in A's grid order
};

// Pairs controller `ca` of `a` with controller `cb` of `b`. False with a message when a
// controller is missing or the two grids do not pair one to one (a cell or trial on one side
// only, a different seed, a repeated episode).
bool compare_controllers(const EpisodeTable& a, const std::string& ca, const EpisodeTable& b,
                         const std::string& cb, Comparison* out, std::string* error);

}  // namespace vs
