#include "spec/expectations.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "episode/outcome.h"
#include "geometry/grid_value.h"
#include "spec/spec_yaml.h"

namespace vs::spec {

namespace {

// An expectation's where: made ready to ask of every row: its lists sorted once, each row
// looked up by binary search (a where: may list 10^6 magnitudes, the results hold 10^7 rows).
class Selection {
 public:
  explicit Selection(const ExpectationWhere& w)
      : controller_(w.controller.begin(), w.controller.end()), task_(w.task.begin(), w.task.end()),
        magnitude_(w.magnitude), sigma_px_(w.sigma_px) {
    for (DepthMode m : w.depth) depth_.insert(depth_name(m));
    std::sort(magnitude_.values.begin(), magnitude_.values.end());
    std::sort(sigma_px_.values.begin(), sigma_px_.values.end());
  }
  bool selects(const EpisodeRow& r) const {
    return in(controller_, r.controller) && in(task_, r.task) && in(depth_, r.depth) &&
           matches(magnitude_, r.magnitude) && matches(sigma_px_, r.sigma_px);
  }

 private:
  static bool in(const std::set<std::string>& names, const std::string& v) {
    return names.empty() || names.count(v) != 0;
  }
  // ValueFilter::matches, on sorted values.
  static bool matches(const ValueFilter& f, double v) {
    if (f.is_range || f.values.empty()) return f.matches(v);
    return on_sorted_grid(f.values, v);
  }
  std::set<std::string> controller_, task_, depth_;
  ValueFilter magnitude_, sigma_px_;
};

std::string describe(const EpisodeRow& r) {
  return r.controller + " magnitude " + format_number(r.magnitude) + " depth " + r.depth +
         " sigma_px " + format_number(r.sigma_px) + " trial " + std::to_string(r.trial);
}

bool is_success_word(const std::string& outcome) {
  Outcome o;
  return parse_outcome(outcome, &o) && is_success(o);
}

// Whether `outcome` is one of `words`, with the shorthands success (converged, steady) and
// failure (every other outcome).
bool outcome_allowed(const std::vector<std::string>& words, const std::string& outcome) {
  for (const std::string& w : words) {
    if (w == outcome) return true;
    if (w == "success" && is_success_word(outcome)) return true;
    if (w == "failure" && !is_success_word(outcome)) return true;
  }
  return false;
}

// "converged 12, retreat 3", in the order of episode/outcome.h (unknown words last).
std::string outcome_counts(const std::vector<const EpisodeRow*>& rows) {
  std::map<std::string, int> counts;
  for (const EpisodeRow* r : rows) ++counts[r->outcome];
  std::string s;
  auto add = [&](const std::string& w) {
    auto it = counts.find(w);
    if (it == counts.end()) return;
    s += (s.empty() ? "" : ", ") + w + " " + std::to_string(it->second);
    counts.erase(it);
  };
  for (int i = 0; i < kNumOutcomes; ++i) add(outcome_name(static_cast<Outcome>(i)));
  while (!counts.empty()) add(counts.begin()->first);
  return s;
}

std::string bounds_text(const Expectation& e) {
  if (e.min && e.max) return "in " + format_number(*e.min) + ".." + format_number(*e.max);
  if (e.min) return ">= " + format_number(*e.min);
  if (e.max) return "<= " + format_number(*e.max);
  return "";
}

bool within(const Expectation& e, double v) {
  if (!std::isfinite(v)) return false;
  if (e.min && v < *e.min) return false;
  if (e.max && v > *e.max) return false;
  return true;
}

void evaluate_outcome(const Expectation& e, const std::vector<const EpisodeRow*>& sel,
                      Verdict* v) {
  std::vector<const EpisodeRow*> bad;
  for (const EpisodeRow* r : sel)
    if (!outcome_allowed(e.outcome, r->outcome)) bad.push_back(r);
  v->held = bad.empty();
  v->measured = outcome_counts(sel);
  if (!bad.empty())
    v->measured += "; " + std::to_string(bad.size()) + " not " + [&] {
      std::string w;
      for (const std::string& x : e.outcome) w += (w.empty() ? "" : "|") + x;
      return w;
    }() + ", first: " + describe(*bad.front()) + " " + bad.front()->outcome;
}

void evaluate_rate(const Expectation& e, const std::vector<const EpisodeRow*>& sel, Verdict* v) {
  int k = 0;
  for (const EpisodeRow* r : sel) k += is_success_word(r->outcome) ? 1 : 0;
  const double rate = static_cast<double>(k) / static_cast<double>(sel.size());
  // The rate is a ratio of integers: compare k against the bound times n with a little slack,
  // so that {min: 0.3} holds for 3 of 10 although 3.0 / 10 != 0.3 in binary.
  const double n = static_cast<double>(sel.size());
  v->held = (!e.min || k >= *e.min * n - 1e-9) && (!e.max || k <= *e.max * n + 1e-9);
  v->measured = format_number(std::round(rate * 1e4) / 1e4) + " (" + std::to_string(k) + " of " +
                std::to_string(sel.size()) + " succeeded; expected " + bounds_text(e) + ")";
}

void evaluate_metric(const Expectation& e, const std::vector<const EpisodeRow*>& sel,
                     Verdict* v) {
  if (e.mean) {
    double sum = 0;
    for (const EpisodeRow* r : sel) sum += r->metric(e.metric);
    const double mean = sum / static_cast<double>(sel.size());
    v->held = within(e, mean);
    v->measured = "mean " + e.metric + " " + format_number(mean) + " over " +
                  std::to_string(sel.size()) + " (expected " + bounds_text(e) + ")";
    return;
  }
  // Every value: report the extremes the bounds constrain; a non-finite value (a metric that
  // blew up) is the worst on either side.
  auto value = [&](const EpisodeRow* r) { return r->metric(e.metric); };
  const EpisodeRow* lo = sel.front();
  const EpisodeRow* hi = sel.front();
  const EpisodeRow* non_finite = nullptr;
  for (const EpisodeRow* r : sel) {
    const double x = value(r);
    if (!std::isfinite(x)) {
      if (!non_finite) non_finite = r;
      continue;
    }
    if (!std::isfinite(value(lo)) || x < value(lo)) lo = r;
    if (!std::isfinite(value(hi)) || x > value(hi)) hi = r;
  }
  if (non_finite) lo = hi = non_finite;
  v->held = true;
  for (const EpisodeRow* r : sel) v->held = v->held && within(e, value(r));
  std::string m;
  if (e.min) m += "min " + e.metric + " " + format_number(value(lo)) + " (" + describe(*lo) + ")";
  if (e.max)
    m += std::string(m.empty() ? "" : ", ") + "max " + e.metric + " " + format_number(value(hi)) +
         " (" + describe(*hi) + ")";
  v->measured = m + "; expected every value " + bounds_text(e);
}

}  // namespace

bool ValueFilter::matches(double v) const {
  if (is_range) return (v >= from || same_grid_value(v, from)) && (v <= to || same_grid_value(v, to));
  if (values.empty()) return true;
  for (double x : values)
    if (same_grid_value(v, x)) return true;
  return false;
}

const std::vector<std::string>& expectation_metric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const MetricInfo& m : metric_table())
      if (m.summary == Summary::kMeanStd) n.push_back(m.name);
    return n;
  }();
  return names;
}

double EpisodeRow::metric(const std::string& name) const {
  const MetricInfo* m = find_metric(name);
  if (!m || m->summary != Summary::kMeanStd) return std::numeric_limits<double>::quiet_NaN();
  switch (m->id) {
#define VS_METRIC(cxx_type, name, unit, accumulate, summary) \
  case Metric::name: return name;
#include "episode/metric_table.inc"
#undef VS_METRIC
  }
  return std::numeric_limits<double>::quiet_NaN();
}

const char* Verdict::verdict() const {
  switch (result) {
    case Result::kPass: return "pass";
    case Result::kFail: return "fail";
    case Result::kKnownDifference: return "known_difference";
    case Result::kEmptySelection: return "empty_selection";
  }
  return "?";
}

std::vector<Verdict> evaluate(const std::vector<Expectation>& expectations,
                              const std::vector<EpisodeRow>& rows) {
  std::vector<Verdict> verdicts;
  for (const Expectation& e : expectations) {
    Verdict v;
    v.id = e.id;
    v.paper = e.paper;
    v.claim = e.claim;
    v.status = e.status;
    std::vector<const EpisodeRow*> sel;
    const Selection where(e.where);
    for (const EpisodeRow& r : rows)
      if (where.selects(r)) sel.push_back(&r);
    v.selected = static_cast<int>(sel.size());
    if (sel.empty()) {
      v.result = Verdict::Result::kEmptySelection;
      v.measured = "no episode selected";
      SpecError err{e.source_file, e.source_line, e.source_column, "expect '" + e.id + "'",
                    "the selection matches no episode", "a where: that selects episodes"};
      v.error = err.str();
      verdicts.push_back(v);
      continue;
    }
    switch (e.kind) {
      case Expectation::Kind::kOutcome: evaluate_outcome(e, sel, &v); break;
      case Expectation::Kind::kSuccessRate: evaluate_rate(e, sel, &v); break;
      case Expectation::Kind::kMetric: evaluate_metric(e, sel, &v); break;
    }
    if (e.status == "known_difference")
      v.result = Verdict::Result::kKnownDifference;
    else
      v.result = v.held ? Verdict::Result::kPass : Verdict::Result::kFail;
    verdicts.push_back(v);
  }
  return verdicts;
}

}  // namespace vs::spec
