// A spec's `expect:` entries: what the finished results must show. Parsed and
// validated by spec/spec_yaml.cpp with the rest of the spec; evaluated after the sweep by
// spec/expectations.h, never inside the episode loop.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "control/depth_estimate.h"

namespace vs::spec {

// magnitude / sigma_px in a `where:`: a value, a list of values, or an inclusive {from, to}.
// Matching allows 1e-9 relative slack, so 0.3 matches the grid's 0.3 however it was computed.
struct ValueFilter {
  std::vector<double> values;  // used when !is_range; empty = match all
  bool is_range = false;
  double from = 0, to = 0;     // inclusive, from <= to
  bool match_all() const { return !is_range && values.empty(); }
  bool matches(double v) const;
};

// Which episodes an expectation looks at. Each field left out matches everything.
struct ExpectationWhere {
  std::vector<std::string> controller;  // registry names
  std::vector<DepthMode> depth;
  std::vector<std::string> task;        // task kind names (scene/task.h)
  ValueFilter magnitude;                // degrees or metres, as the task's magnitudes
  ValueFilter sigma_px;
};

struct Expectation {
  std::string id;     // unique within the spec, [A-Za-z0-9_.-]+
  std::string paper;  // section, e.g. "4.1.2"
  std::string claim;  // the finding, in words
  ExpectationWhere where;

  // Exactly one condition.
  enum class Kind { kOutcome, kSuccessRate, kMetric };
  Kind kind = Kind::kOutcome;
  // kOutcome: every selected episode ends in one of these words: outcome names
  // (episode/outcome.h) or the shorthands "success" (converged, steady) and "failure" (the rest).
  std::vector<std::string> outcome;
  // kSuccessRate: bounds on the fraction of selected episodes that succeed, in [0, 1].
  // kMetric with mean = false: bounds every selected value must respect; with mean = true:
  // bounds on the mean over the selection. Bounds are inclusive; at least one is set.
  std::optional<double> min, max;
  std::string metric;  // kMetric: a summarised metric of episode/metrics.csv
                       // (expectation_metric_names(): iterations, final_error_px, ...)
  bool mean = false;

  std::string status = "expected";  // expected | known_difference (evaluated, never fails)
  std::string reason;               // why it is a known difference; required with it

  // Where `where:` (or the entry itself, when it has none) was written: the evaluator reports
  // an empty selection as file:line:column. 1-based; file is "--set" for an override.
  std::string source_file;
  int source_line = 0;
  int source_column = 0;
};

// The metric names an expectation may use, in the results' column order.
const std::vector<std::string>& expectation_metric_names();

}  // namespace vs::spec
