// Expectations at the edge: episode rows for the evaluator, expectations.csv, and the check
// that every selection matches some episode of the grid (done before anything runs).
#pragma once

#include <string>
#include <vector>

#include "spec/expectations.h"
#include "sweep/sweep.h"

namespace vs::cli {

// Rows of the episodes in `plan` (identification only when `results` is null).
std::vector<spec::EpisodeRow> episode_rows(const SweepPlan& plan,
                                           const std::vector<EpisodeResult>* results);

// Errors ("file:line:column: expect[i].where: ...") for selections that match no episode of
// s's grid. The grid is the product of its axes and a selection a condition on each axis, so a
// selection matches some episode exactly when each axis has a value it accepts: found without
// expanding the grid.
std::vector<std::string> empty_selections(const spec::Spec& s);

// expectations.csv: id,paper,claim,status,verdict,measured,selected,reason (RFC 4180 quoting);
// `reason` is the spec's reason for a known difference.
std::string expectations_csv(const std::vector<spec::Expectation>& expectations,
                             const std::vector<spec::Verdict>& verdicts);

// On stdout: "<study>: expectations: P pass, F fail, K known differences" and one FAIL line per
// failed expectation (nothing without verdicts). Returns the number that fail the run.
int report_verdicts(const std::string& study, const std::vector<spec::Verdict>& verdicts);

// RFC 4180 CSV, for reading expectations.csv back; `lines` (when given) gets the line (from 1)
// each row starts on.
std::vector<std::vector<std::string>> parse_csv(const std::string& text,
                                                std::vector<int>* lines = nullptr);

}  // namespace vs::cli
