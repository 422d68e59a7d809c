// card.json (card.h): the tests of a law, its paired verdicts, its headline.
#include "card.h"

#include <cctype>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "compare/paired_tests.h"
#include "results/results_dir.h"
#include "spec/spec_yaml.h"

namespace vs::cli {
namespace {

using Json = nlohmann::json;

// One episode as the card reads it.
struct Row {
  std::string controller, task, depth, magnitude_text, sigma_text, outcome;
  double magnitude = 0, sigma_px = 0;
  int trial = 0;
  double iterations = 0, final_error_px = 0, feature_radius_px = 0, camera_distance_m = 0,
         camera_rotation_deg = 0;
  bool success() const { return outcome == "converged" || outcome == "steady"; }
};

double number(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

std::vector<Row> rows_of(const EpisodeTable& t) {
  std::map<std::string, int> col;
  for (std::size_t i = 0; i < t.columns.size(); ++i) col[t.columns[i]] = static_cast<int>(i);
  const auto get = [&](const std::vector<std::string>& r, const char* c) -> std::string {
    const auto it = col.find(c);
    return it == col.end() ? std::string() : r[it->second];
  };
  std::vector<Row> out;
  for (const auto& r : t.rows) {
    Row x;
    x.controller = get(r, "controller");
    x.task = get(r, "task");
    x.depth = get(r, "depth");
    x.magnitude_text = get(r, "magnitude");
    x.sigma_text = get(r, "sigma_px");
    x.outcome = get(r, "outcome");
    x.magnitude = number(x.magnitude_text);
    x.sigma_px = number(x.sigma_text);
    x.trial = std::atoi(get(r, "trial").c_str());
    x.iterations = number(get(r, "iterations"));
    x.final_error_px = number(get(r, "final_error_px"));
    x.feature_radius_px = number(get(r, "max_feature_radius_px"));
    x.camera_distance_m = number(get(r, "max_camera_distance_m"));
    x.camera_rotation_deg = number(get(r, "max_camera_rotation_deg"));
    out.push_back(std::move(x));
  }
  return out;
}

// A test: one (run, task, depth, sigma) cell over the magnitudes; its episodes per law, keyed
// by (magnitude, trial) so that two laws pair by seed.
struct Test {
  std::string id, run, task, depth;
  double sigma_px = 0;
  bool deterministic = false;
  std::map<std::string, std::map<std::pair<double, int>, const Row*>> by_law;
};

// The run's episodes at sigma 0 are copies of trial 0 on the kinematic plant, unless the noise
// kind draws at sigma 0 (outliers).
bool noise_free_is_deterministic(const Json& manifest) {
  const Json& spec = manifest.value("spec", Json::object());
  const Json plant = spec.value("plant", Json::object());
  const Json noise = spec.value("noise", Json::object());
  const std::string plant_kind = plant.is_object() ? plant.value("kind", "kinematic") : "kinematic";
  const std::string noise_kind = noise.is_object() ? noise.value("kind", "gaussian") : "gaussian";
  return plant_kind == "kinematic" && noise_kind != "gaussian_with_outliers";
}

std::vector<Test> tests_of(const std::vector<CardRun>& runs, std::vector<std::vector<Row>>* rows) {
  std::vector<Test> tests;
  rows->clear();
  for (const CardRun& r : runs) rows->push_back(rows_of(r.episodes));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const bool det = noise_free_is_deterministic(runs[k].manifest);
    std::map<std::string, std::size_t> index;
    for (const Row& x : (*rows)[k]) {
      const std::string id = runs[k].name + ":" + x.depth + ":sigma_px=" + x.sigma_text;
      auto [it, fresh] = index.emplace(id, tests.size());
      if (fresh) {
        Test t;
        t.id = id;
        t.run = runs[k].name;
        t.task = x.task;
        t.depth = x.depth;
        t.sigma_px = x.sigma_px;
        t.deterministic = det && x.sigma_px == 0;
        tests.push_back(std::move(t));
      }
      Test& t = tests[it->second];
      if (t.deterministic && x.trial != 0) continue;  // copies of trial 0
      t.by_law[x.controller][{x.magnitude, x.trial}] = &x;
    }
  }
  return tests;
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The q-quantile by linear interpolation between order statistics (numpy's default).
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Json interval(const Interval& i) { return i.defined ? Json::array({i.lo, i.hi}) : Json(); }

Json median_or_null(const std::vector<double>& v) { return v.empty() ? Json() : Json(median_of(v)); }

// Where the steady episodes stalled: per magnitude, how many and their median final error.
Json steady_at(const std::map<std::pair<double, int>, const Row*>& eps) {
  std::map<double, std::vector<double>> errors;
  for (const auto& [key, r] : eps)
    if (r->outcome == "steady") errors[key.first].push_back(r->final_error_px);
  Json out = Json::array();
  for (const auto& [m, e] : errors)
    out.push_back({{"magnitude", m}, {"n", e.size()}, {"median_final_error_px", median_of(e)}});
  return out;
}

Json test_summary(const Test& t, const std::string& law) {
  const auto& eps = t.by_law.at(law);
  int zeroed = 0, steady = 0;
  std::map<std::string, int> failures;
  std::vector<double> iterations, radius, distance, rotation, steady_error;
  for (const auto& [key, r] : eps) {
    zeroed += r->outcome == "converged";
    steady += r->outcome == "steady";
    if (!r->success()) ++failures[r->outcome];
    if (r->success()) iterations.push_back(r->iterations);
    if (r->outcome == "steady") steady_error.push_back(r->final_error_px);
    radius.push_back(r->feature_radius_px);
    distance.push_back(r->camera_distance_m);
    rotation.push_back(r->camera_rotation_deg);
  }
  const int n = static_cast<int>(eps.size()), successes = zeroed + steady;
  Json j = {{"test", t.id}, {"run", t.run}, {"task", t.task}, {"depth", t.depth},
            {"sigma_px", t.sigma_px}, {"deterministic", t.deterministic}, {"n", n},
            {"success_rate", n ? static_cast<double>(successes) / n : 0.0},
            {"zeroed", zeroed}, {"steady", steady}, {"failed", n - successes},
            {"failures", failures}};
  j["success_ci95"] = t.deterministic ? Json() : interval(wilson_interval(successes, n));
  j["median_iterations"] = median_or_null(iterations);
  j["iterations_iqr"] = iterations.empty() ? Json()
                                           : Json::array({quantile(iterations, 0.25), quantile(iterations, 0.75)});
  j["median_max_feature_radius_px"] = median_or_null(radius);
  j["median_max_camera_distance_m"] = median_or_null(distance);
  j["median_max_camera_rotation_deg"] = median_or_null(rotation);
  j["median_steady_final_error_px"] = median_or_null(steady_error);
  j["steady_at"] = steady_at(eps);
  return j;
}

// One paired verdict before the Holm adjustment.
struct Verdict {
  std::string against, test, metric;
  int n_pairs = 0;
  bool tested = false;  // a p-value (noisy test); else counts (deterministic)
  double p = 1, effect = 0;
  bool has_effect = true;
  Interval effect_ci;
  int direction = 0;  // +1 the law is better, -1 worse, 0 neither
};

std::vector<std::pair<const Row*, const Row*>> pairs_of(const Test& t, const std::string& law,
                                                        const std::string& other) {
  std::vector<std::pair<const Row*, const Row*>> out;
  const auto& a = t.by_law.at(law);
  const auto& b = t.by_law.at(other);
  for (const auto& [key, r] : a)
    if (auto it = b.find(key); it != b.end()) out.emplace_back(r, it->second);
  return out;
}

Verdict success_verdict(const Test& t, const std::string& law, const std::string& other) {
  Verdict v;
  v.against = other;
  v.test = t.id;
  v.metric = "success";
  PairedCounts c;
  for (const auto& [a, b] : pairs_of(t, law, other)) {
    const bool sa = a->success(), sb = b->success();
    (sa && sb ? c.both : sa ? c.a_only : sb ? c.b_only : c.neither) += 1;
  }
  v.n_pairs = c.n();
  const ProportionDifference d = paired_proportion_difference(c);
  v.effect = d.difference;
  v.direction = c.a_only > c.b_only ? 1 : c.a_only < c.b_only ? -1 : 0;
  v.tested = !t.deterministic;
  if (v.tested) {
    v.p = mcnemar_exact_p(c.a_only, c.b_only);
    v.effect_ci = d.ci95;
  }
  return v;
}

Verdict iterations_verdict(const Test& t, const std::string& law, const std::string& other) {
  Verdict v;
  v.against = other;
  v.test = t.id;
  v.metric = "iterations";
  std::vector<double> a, b, d;
  for (const auto& [x, y] : pairs_of(t, law, other))
    if (x->success() && y->success()) {
      a.push_back(x->iterations);
      b.push_back(y->iterations);
      d.push_back(x->iterations - y->iterations);
    }
  v.n_pairs = static_cast<int>(d.size());
  v.has_effect = !d.empty();
  const MedianDifference m = median_difference(d);
  v.effect = m.median;
  v.tested = !t.deterministic;
  if (!v.tested) {
    v.direction = m.median < 0 ? 1 : m.median > 0 ? -1 : 0;  // fewer iterations is better
    return v;
  }
  v.effect_ci = m.ci95;
  const SignedRank w = wilcoxon_signed_rank(a, b);
  v.p = w.p;
  const double centre = w.n * (w.n + 1) / 4.0;  // W+ expected under the null
  v.direction = w.w_plus < centre ? 1 : w.w_plus > centre ? -1 : 0;
  return v;
}

std::string verdict_word(const Verdict& v, double p_adjusted) {
  if (v.n_pairs == 0 || !v.has_effect) return "too few trials to tell";
  if (!v.tested) return v.direction > 0 ? "better" : v.direction < 0 ? "worse" : "no difference";
  if (smallest_paired_p(v.n_pairs) >= 0.05) return "too few trials to tell";
  if (p_adjusted < 0.05 && v.direction != 0) return v.direction > 0 ? "better" : "worse";
  return "no difference";
}

Json verdicts_json(const std::vector<Verdict>& vs) {
  std::vector<double> raw;
  for (const Verdict& v : vs)
    if (v.tested && v.has_effect) raw.push_back(v.p);
  const std::vector<double> adjusted = holm_adjust(raw);
  Json out = Json::array();
  std::size_t k = 0;
  for (const Verdict& v : vs) {
    const bool has_p = v.tested && v.has_effect;
    const double p_adj = has_p ? adjusted[k++] : 1.0;
    out.push_back({{"against", v.against}, {"test", v.test}, {"metric", v.metric},
                   {"n_pairs", v.n_pairs}, {"p_value", has_p ? Json(v.p) : Json()},
                   {"p_adjusted", has_p ? Json(p_adj) : Json()},
                   {"effect", v.has_effect ? Json(v.effect) : Json()},
                   {"effect_ci95", has_p ? interval(v.effect_ci) : Json()},
                   {"verdict", verdict_word(v, p_adj)}});
  }
  return out;
}

std::string pct(double x) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(0);
  s << 100 * x << " %";
  return s.str();
}

std::string task_unit(const std::string& task) {
  return task == "optical_axis_translation" ? " m" : task == "random_pose" ? "" : " deg";
}

// "optical_axis_rotation: every start up to 160 deg" at >= 95 % success (true depth, sigma 0).
Json reach_lines(const std::vector<Test>& tests, const std::string& law) {
  Json out = Json::array();
  for (const Test& t : tests) {
    if (t.sigma_px != 0 || t.depth != "true_depth" || t.task == "random_pose" ||
        t.task == "poses" || !t.by_law.count(law))
      continue;
    std::map<double, std::pair<int, int>> at;  // |magnitude| -> successes, episodes
    std::set<double> steady;                     // |magnitude| with a steady episode
    for (const auto& [key, r] : t.by_law.at(law)) {
      auto& c = at[std::abs(key.first)];
      c.first += r->success();
      ++c.second;
      if (r->outcome == "steady") steady.insert(std::abs(key.first));
    }
    double reach = -1;
    std::string stalls;
    for (const auto& [m, c] : at) {
      if (c.first < 0.95 * c.second) break;
      reach = m;
      if (steady.count(m)) stalls += (stalls.empty() ? "" : ", ") + spec::format_number(m);
    }
    std::string line = t.task + " (true depth, no noise): ";
    if (reach < 0) {
      line += "fails from the smallest start";
    } else {
      line += "succeeds in >= 95 % up to |" + spec::format_number(reach) + "|" + task_unit(t.task);
      if (reach == at.rbegin()->first) line += " (the whole range)";
      if (!stalls.empty()) line += "; steady (a stall, not a zeroed error) at |" + stalls + "|";
    }
    out.push_back(line);
  }
  return out;
}

// Success pooled over the tests by one key (sigma or depth): "0 px 98 %, 0.4 px 95 %".
std::string pooled(const std::vector<Test>& tests, const std::string& law, bool by_sigma) {
  std::map<std::string, std::pair<int, int>> by;
  std::vector<std::string> order;
  for (const Test& t : tests) {
    if (!t.by_law.count(law)) continue;
    const std::string key = by_sigma ? spec::format_number(t.sigma_px) + " px" : t.depth;
    if (!by.count(key)) order.push_back(key);
    for (const auto& [k, r] : t.by_law.at(law)) {
      by[key].first += r->success();
      ++by[key].second;
    }
  }
  if (by_sigma) std::sort(order.begin(), order.end(), [](const std::string& a, const std::string& b) {
      return number(a) < number(b);
    });
  std::string s;
  for (const std::string& k : order)
    s += (s.empty() ? "" : ", ") + k + " " + pct(static_cast<double>(by[k].first) / by[k].second);
  return s;
}

Json headline(const std::vector<Test>& tests, const std::string& law, const Json& verdicts) {
  Json h = reach_lines(tests, law);
  h.push_back("success by pixel noise (every test pooled): " + pooled(tests, law, true));
  h.push_back("success by depth estimate (every test pooled): " + pooled(tests, law, false));
  // The strongest paired differences on success: decided verdicts, largest |effect| first.
  std::vector<const Json*> decided;
  for (const Json& v : verdicts)
    if (v["metric"] == "success" && (v["verdict"] == "better" || v["verdict"] == "worse"))
      decided.push_back(&v);
  std::stable_sort(decided.begin(), decided.end(), [](const Json* a, const Json* b) {
    return std::abs((*a)["effect"].get<double>()) > std::abs((*b)["effect"].get<double>());
  });
  for (std::size_t i = 0; i < decided.size() && i < 3; ++i) {
    const Json& v = *decided[i];
    std::string line = v["verdict"].get<std::string>() + " than " + v["against"].get<std::string>() +
                       " on " + v["test"].get<std::string>() + ": success " +
                       (v["effect"].get<double>() > 0 ? "+" : "") + pct(v["effect"].get<double>());
    if (!v["p_adjusted"].is_null()) {
      char p[32];
      std::snprintf(p, sizeof p, "%.2g", v["p_adjusted"].get<double>());
      line += std::string(" (Holm-adjusted p ") + p + ")";
    }
    else line += " (deterministic: counts over the magnitudes)";
    h.push_back(line);
  }
  if (decided.empty()) h.push_back("no paired difference in success against the other laws");
  return h;
}

Json law_gains(const std::vector<CardRun>& runs, const std::string& law) {
  Json g = Json::object();
  for (const CardRun& r : runs) {
    const Json gains = r.manifest.value("gains", Json::object());
    if (gains.is_object() && gains.contains(law)) g[r.name] = gains[law];
  }
  return g;
}

Json specs_json(const std::vector<CardRun>& runs) {
  Json s = Json::array();
  for (const CardRun& r : runs) {
    const Json spec = r.manifest.value("spec", Json::object());
    s.push_back({{"name", r.name}, {"file", r.spec},
                 {"spec_sha256", r.manifest.value("spec_sha256", "")},
                 {"camera", spec.is_object() ? spec.value("camera", Json()) : Json()}});
  }
  return s;
}

Json timings_json(const std::vector<CardRun>& runs) {
  Json t = Json::object();
  for (const CardRun& r : runs)
    t[r.name] = {{"wall_s", r.manifest.value("wall_s", 0.0)},
                 {"timings", r.manifest.value("timings", Json::object())}};
  return t;
}

std::string bibtex(const CardInputs& in, const std::string& law, const std::string& digest) {
  std::string key = "vsbench_" + in.suite + "_v" + std::to_string(in.suite_version) + "_" + law;
  for (char& c : key)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return "@misc{" + key + ",\n  title = {{vsbench} benchmark card: " + law + " on the " + in.suite +
         " suite, version " + std::to_string(in.suite_version) + "},\n  note = {vsbench " +
         in.vsbench_version + " (commit " + in.vsbench_commit + "), suite " + in.suite + " version " +
         std::to_string(in.suite_version) + " (digest " + in.suite_digest.substr(0, 16) +
         "), card digest " + digest + "; performance tests of Gans, Hutchinson and Corke, "
         "IJRR 22(10-11), 2003}\n}\n";
}

}  // namespace

std::string card_digest(const Json& card) {
  Json c = card;
  for (const char* k : {"digest", "timings", "bibtex"}) c.erase(k);
  return sha256_hex(c.dump());
}

Json card_json(const CardInputs& in, const std::string& law) {
  std::vector<std::vector<Row>> rows;
  const std::vector<Test> tests = tests_of(in.runs, &rows);
  Json card = Json::object();
  const auto it = std::find_if(in.laws.begin(), in.laws.end(), [&](const CardLaw& l) { return l.name == law; });
  card["suite"] = in.suite;
  card["suite_version"] = in.suite_version;
  card["suite_digest"] = in.suite_digest;
  card["vsbench_version"] = in.vsbench_version;
  card["vsbench_commit"] = in.vsbench_commit;
  card["law"] = {{"name", law}, {"given", it == in.laws.end() ? "" : it->given},
                 {"kind", it == in.laws.end() ? "" : it->kind}};
  card["gains"] = law_gains(in.runs, law);
  card["specs"] = specs_json(in.runs);
  card["tests"] = Json::array();
  std::vector<Verdict> verdicts;
  for (const Test& t : tests) {
    if (!t.by_law.count(law)) continue;
    card["tests"].push_back(test_summary(t, law));
    for (const CardLaw& other : in.laws) {
      if (other.name == law || !t.by_law.count(other.name)) continue;
      verdicts.push_back(success_verdict(t, law, other.name));
      verdicts.push_back(iterations_verdict(t, law, other.name));
    }
  }
  card["verdicts"] = verdicts_json(verdicts);
  card["headline"] = headline(tests, law, card["verdicts"]);
  card["digest"] = card_digest(card);
  card["bibtex"] = bibtex(in, law, card["digest"].get<std::string>());
  card["timings"] = timings_json(in.runs);
  return card;
}

}  // namespace vs::cli
