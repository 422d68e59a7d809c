#include "expect_io.h"

#include <algorithm>
#include <iostream>
#include <sstream>

namespace vs::cli {

std::vector<spec::EpisodeRow> episode_rows(const SweepPlan& plan,
                                           const std::vector<EpisodeResult>* results) {
  std::vector<spec::EpisodeRow> rows;
  rows.reserve(plan.episodes.size());
  for (std::size_t i = 0; i < plan.episodes.size(); ++i) {
    const Episode& e = plan.episodes[i];
    spec::EpisodeRow r;
    r.controller = e.controller;
    r.task = e.task;
    r.magnitude = e.magnitude;
    r.depth = depth_name(e.depth);
    r.sigma_px = e.sigma_px;
    r.trial = e.trial;
    if (results) {
      const EpisodeResult& x = (*results)[i];
      r.outcome = outcome_name(x.outcome);
#define VS_METRIC(cxx_type, name, unit, accumulate, summary) r.name = static_cast<double>(x.name);
#include "episode/metric_table.inc"
#undef VS_METRIC
    } else {
      r.outcome = "converged";
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<std::string> empty_selections(const spec::Spec& s) {
  if (!s.is_servo()) return {};  // the homography study has no expectations
  auto any_of = [](const auto& axis, const auto& accepts) {
    return std::any_of(axis.begin(), axis.end(), accepts);
  };
  auto listed = [](const auto& list, const auto& v) {
    return list.empty() || std::find(list.begin(), list.end(), v) != list.end();
  };
  const std::vector<std::string> controllers = s.servo().controller_names();
  const std::vector<std::string> task{task_name(s.task.kind)};
  std::vector<std::string> errors;
  for (const spec::Expectation& e : s.servo().expect) {
    const spec::ExpectationWhere& w = e.where;
    const bool selects_some =
        s.noise.trials > 0 &&
        any_of(controllers, [&](const std::string& c) { return listed(w.controller, c); }) &&
        any_of(task, [&](const std::string& t) { return listed(w.task, t); }) &&
        any_of(s.servo().depth, [&](DepthMode d) { return listed(w.depth, d); }) &&
        any_of(s.task.magnitudes.values, [&](double m) { return w.magnitude.matches(m); }) &&
        any_of(s.noise.sigma_px.values, [&](double sigma) { return w.sigma_px.matches(sigma); });
    // The evaluator's own message for an empty selection, from no rows at all.
    if (!selects_some) errors.push_back(spec::evaluate({e}, {}).front().error);
  }
  return errors;
}

namespace {
std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}
}  // namespace

std::string expectations_csv(const std::vector<spec::Expectation>& expectations,
                             const std::vector<spec::Verdict>& verdicts) {
  std::ostringstream os;
  os << "id,paper,claim,status,verdict,measured,selected,reason\n";
  for (std::size_t i = 0; i < verdicts.size(); ++i) {
    const auto& v = verdicts[i];
    const std::string reason = i < expectations.size() ? expectations[i].reason : "";
    os << quote(v.id) << ',' << quote(v.paper) << ',' << quote(v.claim) << ',' << quote(v.status)
       << ',' << v.verdict() << ',' << quote(v.measured) << ',' << v.selected << ','
       << quote(reason) << '\n';
  }
  return os.str();
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text, std::vector<int>* lines) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  int line = 1, row_line = 1;  // the current line, the line the current row started on
  const auto end_row = [&] {
    row.push_back(field);
    rows.push_back(row);
    if (lines) lines->push_back(row_line);
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (!any && field.empty() && row.empty()) row_line = line;
    if (c == '\n') ++line;
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i, ++line;
      if (any || !field.empty()) end_row();
      row.clear();
      field.clear();
      any = false;
    } else {
      field += c;
      any = true;
    }
  }
  if (any || !field.empty()) end_row();
  return rows;
}

int report_verdicts(const std::string& study, const std::vector<spec::Verdict>& verdicts) {
  int failed = 0, known = 0, passed = 0;
  for (const auto& v : verdicts) {
    if (v.fails_run()) ++failed;
    else if (v.result == spec::Verdict::Result::kKnownDifference) ++known;
    else if (v.result == spec::Verdict::Result::kPass) ++passed;
  }
  if (!verdicts.empty())
    std::cout << study << ": expectations: " << passed << " pass, " << failed << " fail, " << known
              << " known differences\n";
  for (const auto& v : verdicts)
    if (v.fails_run())
      std::cout << "  FAIL " << v.id << (v.paper.empty() ? "" : " (" + v.paper + ")") << ": "
                << v.claim << " -- measured " << v.measured << "\n";
  return failed;
}

}  // namespace vs::cli
