#include "compare/paired_comparison.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <sstream>
#include <tuple>
#include <utility>
#include <vector>

#include "geometry/grid_value.h"

namespace vs {
namespace {

// The columns that say which episode a row is, and those that are no metric.
const char* const kKeyColumns[] = {"controller", "task", "magnitude", "depth", "sigma_px",
                                   "trial", "seed", "outcome"};
const char* const kNotMetrics[] = {"wall_us"};

bool is_key(const std::string& c) {
  return std::find(std::begin(kKeyColumns), std::end(kKeyColumns), c) != std::end(kKeyColumns);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

bool number(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

struct Key {
  std::string task, magnitude, depth, sigma, trial;
  bool operator<(const Key& o) const {
    return std::tie(task, magnitude, depth, sigma, trial) <
           std::tie(o.task, o.magnitude, o.depth, o.sigma, o.trial);
  }
  std::string text() const {
    return task + " magnitude " + magnitude + ", depth " + depth + ", sigma_px " + sigma +
           ", trial " + trial;
  }
};

int column(const EpisodeTable& t, const std::string& name) {
  const auto it = std::find(t.columns.begin(), t.columns.end(), name);
  return it == t.columns.end() ? -1 : static_cast<int>(it - t.columns.begin());
}

bool success(const std::string& outcome) { return outcome == "converged" || outcome == "steady"; }

}  // namespace

bool parse_episode_table(const std::string& text, const std::string& source, EpisodeTable* out,
                         std::string* error, const std::atomic<bool>* stop) {
  std::istringstream in(text);
  std::string line;
  out->source = source;
  if (!std::getline(in, line)) {
    *error = source + ": empty file (expected an episodes.csv)";
    return false;
  }
  out->columns = split(line);
  // The key columns, and iterations: every comparison pairs them (Wilcoxon's test on iterations).
  std::vector<const char*> required(std::begin(kKeyColumns), std::end(kKeyColumns));
  required.push_back("iterations");
  for (const char* k : required)
    if (column(*out, k) < 0) {
      *error = source + ":1: no column '" + k + "' (not an episodes.csv)";
      return false;
    }
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (n % 4096 == 0 && stop && stop->load()) {
      *error = source + ":" + std::to_string(n) + ": interrupted";
      return false;
    }
    if (line.empty()) continue;
    std::vector<std::string> row = split(line);
    if (row.size() != out->columns.size()) {
      *error = source + ":" + std::to_string(n) + ": " + std::to_string(row.size()) +
               " fields, the header has " + std::to_string(out->columns.size());
      return false;
    }
    out->rows.push_back(std::move(row));
  }
  return true;
}

std::vector<std::string> table_controllers(const EpisodeTable& t) {
  std::vector<std::string> names;
  const int c = column(t, "controller");
  for (const auto& r : t.rows)
    if (std::find(names.begin(), names.end(), r[c]) == names.end()) names.push_back(r[c]);
  return names;
}

namespace {

// Metrics: iterations first, then every other non-key numeric column both tables have.
std::vector<std::string> shared_metrics(const EpisodeTable& a, const EpisodeTable& b) {
  std::vector<std::string> metrics = {"iterations"};
  for (const std::string& c : a.columns)
    if (!is_key(c) && c != "iterations" && column(b, c) >= 0 &&
        std::find(std::begin(kNotMetrics), std::end(kNotMetrics), c) == std::end(kNotMetrics))
      metrics.push_back(c);
  return metrics;
}

// The texts of a grid column (magnitude, sigma_px) in both tables, each mapped to one text for
// its grid value: the texts of numbers that are one grid value (same_grid_value: "0.3" and
// "0.30000000000000004", 0.1 * 3) map to the same text, so that the tables pair by value, not
// by spelling.
using GridTexts = std::map<std::string, std::string>;
GridTexts grid_texts(const EpisodeTable& a, const EpisodeTable& b, const std::string& name) {
  GridTexts texts;
  std::vector<std::pair<double, std::string>> values;
  for (const EpisodeTable* t : {&a, &b}) {
    const int c = column(*t, name);
    for (const auto& r : t->rows) {
      double v = 0;
      if (texts.emplace(r[c], r[c]).second && number(r[c], &v)) values.emplace_back(v, r[c]);
    }
  }
  std::sort(values.begin(), values.end());
  const std::pair<double, std::string>* value = nullptr;  // the grid value of the texts so far
  for (const auto& text : values) {
    if (value && same_grid_value(text.first, value->first)) texts[text.second] = value->second;
    else value = &text;
  }
  return texts;
}

// One side of the comparison: a controller's episodes of a table, by what pairs them.
struct Side {
  const EpisodeTable* table;
  std::string controller;
  std::map<Key, const std::vector<std::string>*> rows;
  std::vector<Key> order;  // the table's order

  const std::string& at(const Key& k, int col) const { return (*rows.at(k))[col]; }
};

// The rows of the side's controller, each episode once; false when it has none or one twice.
bool collect_side(Side* s, const GridTexts& magnitudes, const GridTexts& sigmas_px,
                  std::string* error) {
  const EpisodeTable& t = *s->table;
  const int cc = column(t, "controller"), task = column(t, "task"), mag = column(t, "magnitude"),
            dep = column(t, "depth"), sig = column(t, "sigma_px"), tr = column(t, "trial");
  for (const auto& r : t.rows) {
    if (r[cc] != s->controller) continue;
    const Key k{r[task], magnitudes.at(r[mag]), r[dep], sigmas_px.at(r[sig]), r[tr]};
    if (!s->rows.emplace(k, &r).second) {
      *error = t.source + ": controller '" + s->controller + "' has two episodes of " + k.text();
      return false;
    }
    s->order.push_back(k);
  }
  if (s->rows.empty()) {
    std::string known;
    for (const std::string& n : table_controllers(t)) known += (known.empty() ? "" : ", ") + n;
    *error = t.source + ": no controller '" + s->controller + "' (it has: " + known + ")";
    return false;
  }
  return true;
}

// The two sides pair one to one: the same episodes, each with the same seed (noise draws).
bool check_pairing(const Side (&sides)[2], std::string* error) {
  for (int s = 0; s < 2; ++s)
    for (const Key& k : sides[s].order)
      if (!sides[1 - s].rows.count(k)) {
        *error = "the grids differ: " + sides[s].table->source + " (" + sides[s].controller +
                 ") has " + k.text() + ", " + sides[1 - s].table->source + " (" +
                 sides[1 - s].controller + ") has not (" + std::to_string(sides[0].rows.size()) +
                 " vs " + std::to_string(sides[1].rows.size()) + " episodes)";
        return false;
      }
  const int seed_a = column(*sides[0].table, "seed"), seed_b = column(*sides[1].table, "seed");
  for (const Key& k : sides[0].order)
    if (sides[0].at(k, seed_a) != sides[1].at(k, seed_b)) {
      *error = "the seeds differ at " + k.text() + " (" + sides[0].at(k, seed_a) + " vs " +
               sides[1].at(k, seed_b) + "): not the same noise draws";
      return false;
    }
  return true;
}

// The episodes grouped by grid cell (task, magnitude, depth, sigma), cells and trials in order.
std::vector<std::vector<Key>> cells_of(const std::vector<Key>& order) {
  std::map<std::tuple<std::string, std::string, std::string, std::string>, std::size_t> cell_of;
  std::vector<std::vector<Key>> members;
  for (const Key& k : order) {
    const auto id = std::make_tuple(k.task, k.magnitude, k.depth, k.sigma);
    auto [it, fresh] = cell_of.emplace(id, members.size());
    if (fresh) members.emplace_back();
    members[it->second].push_back(k);
  }
  return members;
}

// One cell's paired episodes: success rates, discordant pairs, each metric's means and, on a
// noisy cell, the paired tests.
CellComparison compare_cell(const std::vector<Key>& keys, const Side (&sides)[2],
                            const std::vector<std::string>& metrics) {
  const EpisodeTable &a = *sides[0].table, &b = *sides[1].table;
  CellComparison c;
  c.task = keys[0].task;
  c.depth = keys[0].depth;
  number(keys[0].magnitude, &c.magnitude);
  number(keys[0].sigma, &c.sigma_px);
  c.n = static_cast<int>(keys.size());
  const int out_a = column(a, "outcome"), out_b = column(b, "outcome");
  for (const Key& k : keys) {
    const bool sa = success(sides[0].at(k, out_a)), sb = success(sides[1].at(k, out_b));
    c.success_a += sa;
    c.success_b += sb;
    c.a_only += sa && !sb;
    c.b_only += sb && !sa;
  }
  c.success_a /= c.n;
  c.success_b /= c.n;
  std::vector<double> it_a, it_b;
  for (const std::string& m : metrics) {
    MetricDifference d{m, 0, 0};
    const int ma = column(a, m), mb = column(b, m);
    int na = 0, nb = 0;
    for (const Key& k : keys) {
      double va = 0, vb = 0;
      if (number(sides[0].at(k, ma), &va)) d.mean_a += va, ++na;
      if (number(sides[1].at(k, mb), &vb)) d.mean_b += vb, ++nb;
      if (m == "iterations") it_a.push_back(va), it_b.push_back(vb);
    }
    if (na) d.mean_a /= na;
    if (nb) d.mean_b /= nb;
    c.metrics.push_back(d);
  }
  if (c.sigma_px > 0) {
    c.tested = true;
    c.mcnemar_p = mcnemar_exact_p(c.a_only, c.b_only);
    c.iterations_test = wilcoxon_signed_rank(it_b, it_a);
  }
  return c;
}

}  // namespace

bool compare_controllers(const EpisodeTable& a, const std::string& ca, const EpisodeTable& b,
                         const std::string& cb, Comparison* out, std::string* error) {
  Side sides[2] = {{&a, ca, {}, {}}, {&b, cb, {}, {}}};
  const GridTexts magnitudes = grid_texts(a, b, "magnitude"), sigmas_px = grid_texts(a, b, "sigma_px");
  for (Side& s : sides)
    if (!collect_side(&s, magnitudes, sigmas_px, error)) return false;
  if (!check_pairing(sides, error)) return false;
  const std::vector<std::string> metrics = shared_metrics(a, b);
  out->cells.clear();
  for (const std::vector<Key>& keys : cells_of(sides[0].order))
    out->cells.push_back(compare_cell(keys, sides, metrics));
  out->label_a = ca;
  out->label_b = cb;
  return true;
}

}  // namespace vs
