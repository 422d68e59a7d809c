// The benchmark card of one law of a suite run (`vsrun suite`): card.json, the contract
// (docs/RESULTS.md, "card.json"), computed here from the runs' episodes.csv and manifest.json;
// card.md, card.html and the suite's leaderboard are drawn from it by vsplot
// (cli/vsplot_lib/card.py).
//
// A test is one (run, task, depth, sigma) of the suite over the task's magnitudes (or the
// random starts). Where its episodes are deterministic (sigma 0 on the kinematic plant with a
// noise kind that draws nothing at sigma 0: the trials are copies of trial 0), the test counts
// one episode per magnitude, gives no interval, and its verdicts compare counts with p null.
// Elsewhere: Wilson's interval on the success rate, and paired verdicts over the same seeds:
// exact McNemar on success with the paired difference of proportions (Newcombe's interval),
// Wilcoxon's signed-rank test on iterations over the pairs where both succeed with the median
// difference (sign-test interval); p-values Holm-adjusted across the card (compare/paired_tests.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compare/paired_comparison.h"

namespace vs::cli {

// One run of the suite: its results folder, read back.
struct CardRun {
  std::string name;      // the spec's name (the results folder's)
  std::string spec;      // the spec file as the suite names it
  EpisodeTable episodes;
  nlohmann::json manifest;  // manifest.json
};

struct CardLaw {
  std::string name;   // the controller entry
  std::string given;  // the --law text ("" for a built-in law the suite runs anyway)
  std::string kind;   // builtin, variant, python, plugin
};

struct CardInputs {
  std::string suite, suite_digest, vsbench_version, vsbench_commit;
  int suite_version = 0;
  std::vector<CardRun> runs;
  std::vector<CardLaw> laws;  // every law with a card: the built-in ones first
};

// card.json of law `law` (one of inputs.laws). The same inputs give the same bytes (timings
// from the manifests are under "timings" alone, outside the digest).
nlohmann::json card_json(const CardInputs& inputs, const std::string& law);

// What the card's digest covers: the card without "digest", "timings" and "bibtex".
std::string card_digest(const nlohmann::json& card);

}  // namespace vs::cli
