// Evaluating a spec's `expect:` on the finished results: after the sweep, on plain rows, never
// inside the episode loop.
#pragma once

#include <string>
#include <vector>

#include "episode/metrics.h"
#include "spec/expectation.h"

namespace vs::spec {

// One episode as the evaluator sees it: the identification columns and metrics of a row of
// episodes.csv (docs/ARCHITECTURE.md, "Results"). The caller fills it from EpisodeResult or the CSV.
struct EpisodeRow {
  std::string controller;  // registry name
  std::string task;        // task kind name
  double magnitude = 0;    // degrees or metres, as the task
  std::string depth;       // depth mode name: true | goal | initial
  double sigma_px = 0;
  int trial = 0;
  std::string outcome;     // outcome name (episode/outcome.h)
  // One field per metric of episode/metrics.csv (iterations, final_error_px, ...).
#define VS_METRIC(cxx_type, name, unit, accumulate, summary) double name = 0;
#include "episode/metric_table.inc"
#undef VS_METRIC
  // The metric called `name` (expectation_metric_names()); NaN for an unknown name.
  double metric(const std::string& name) const;
};

struct Verdict {
  std::string id, paper, claim;
  std::string status;  // the expectation's: expected | known_difference
  enum class Result { kPass, kFail, kKnownDifference, kEmptySelection };
  Result result = Result::kFail;
  // The condition held on the selection (also computed for known differences, so a report can
  // say when one starts to reproduce). False for an empty selection.
  bool held = false;
  std::string measured;  // what was found: the worst value, the rate, the outcome counts
  int selected = 0;      // episodes in the selection
  // kEmptySelection: "file:line:column: expect[i].where: the selection matches no episode".
  std::string error;

  // pass | fail | known_difference | empty_selection (the expectations.csv word)
  const char* verdict() const;
  // Whether this verdict fails the run (exit 3): a fail of an expected finding. An empty
  // selection is a spec error (exit 2) and is reported through `error`.
  bool fails_run() const { return result == Result::kFail; }
};

// One verdict per expectation, in order.
std::vector<Verdict> evaluate(const std::vector<Expectation>& expectations,
                              const std::vector<EpisodeRow>& rows);

}  // namespace vs::spec
