#include "results/episodes_reader.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <map>
#include <string_view>
#include <tuple>
#include <vector>

#include "geometry/grid_value.h"

namespace vs {

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cols;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cols.push_back(line.substr(start));
      return cols;
    }
    cols.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

// Whole-field parses: "12x" or "" are errors. from_chars reads "nan", "inf", "-inf" as fmt()
// writes them, and the shortest round-trip digits back to the same double.
bool to_double(std::string_view s, double* v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}
template <typename Int>
bool to_int(std::string_view s, Int* v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// The columns read back: the identification columns and the outcome, then the metrics in table
// order.
enum Col { kController, kTask, kMagnitude, kDepth, kSigma, kTrial, kSeed, kOutcome, kNumIdCols };
constexpr int kNumCols = kNumIdCols + kNumMetrics;

const char* column_name(int c) {
  static const char* const kIdNames[kNumIdCols] = {
      "controller", "task", "magnitude", "depth", "sigma_px", "trial", "seed", "outcome"};
  return c < kNumIdCols ? kIdNames[c] : metric_table()[c - kNumIdCols].name;
}

// One row's fields by column, wherever the header put them.
struct Row {
  const std::vector<std::string_view>& fields;
  const std::array<int, kNumCols>& pos;
  std::string_view operator[](int c) const { return fields[pos[c]]; }
};

// Where each column is in the header, or which one it lacks.
bool find_columns(const std::vector<std::string_view>& header, std::array<int, kNumCols>* pos,
                  std::string* why) {
  for (int c = 0; c < kNumCols; ++c) {
    (*pos)[c] = -1;
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == column_name(c)) (*pos)[c] = static_cast<int>(k);
    if ((*pos)[c] < 0) {
      *why = std::string("no column '") + column_name(c) + "' in the header";
      return false;
    }
  }
  return true;
}

// The plan's episodes by what identifies them in a row.
class GridIndex {
 public:
  explicit GridIndex(const std::vector<Episode>& plan) {
    for (const Episode& e : plan) {
      index_.emplace(Key{e.controller, e.magnitude, static_cast<int>(e.depth), e.sigma_px, e.trial},
                     e.id);
      magnitudes_.push_back(e.magnitude);
      sigmas_px_.push_back(e.sigma_px);
    }
    for (std::vector<double>* v : {&magnitudes_, &sigmas_px_}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
  }

  // The id of the row's episode in the grid, or why it has none.
  bool find(const Row& row, std::int64_t* id, std::string* why) const {
    Key key;
    std::get<0>(key) = std::string(row[kController]);
    DepthMode depth;
    const char* bad = nullptr;
    if (!to_double(row[kMagnitude], &std::get<1>(key))) bad = "bad magnitude";
    else if (!parse_depth_mode(std::string(row[kDepth]), &depth)) bad = "bad depth";
    else if (!to_double(row[kSigma], &std::get<3>(key))) bad = "bad sigma_px";
    else if (!to_int(row[kTrial], &std::get<4>(key))) bad = "bad trial";
    if (bad) {
      *why = bad;
      return false;
    }
    std::get<2>(key) = static_cast<int>(depth);
    // A row's magnitude and sigma are the grid's values they are (same_grid_value), so that a
    // value written as 0.3 and one computed as 0.1 * 3 find one episode.
    const double* magnitude = grid_value_of(magnitudes_, std::get<1>(key));
    const double* sigma_px = grid_value_of(sigmas_px_, std::get<3>(key));
    if (magnitude) std::get<1>(key) = *magnitude;
    if (sigma_px) std::get<3>(key) = *sigma_px;
    const auto it = magnitude && sigma_px ? index_.find(key) : index_.end();
    if (it == index_.end()) {
      *why = "episode " + std::string(row[kController]) + " magnitude " +
             std::string(row[kMagnitude]) + " depth " + std::string(row[kDepth]) + " sigma_px " +
             std::string(row[kSigma]) + " trial " + std::string(row[kTrial]) +
             " is not in the spec's grid";
      return false;
    }
    *id = it->second;
    return true;
  }

 private:
  using Key = std::tuple<std::string, double, int, double, int>;  // controller, magnitude,
                                                                  // depth, sigma_px, trial
  std::map<Key, std::int64_t> index_;
  std::vector<double> magnitudes_, sigmas_px_;  // the grid's values, ascending, each once
};

// The row's outcome and metrics, each parsed whole in its metric's type.
bool read_result(const Row& row, EpisodeResult* r, std::string* why) {
  if (!parse_outcome(std::string(row[kOutcome]), &r->outcome)) {
    *why = "bad outcome";
    return false;
  }
  for (const MetricInfo& m : metric_table()) {
    const std::string_view text = row[kNumIdCols + static_cast<int>(m.id)];
    double v = 0;
    std::int64_t count = 0;
    const bool parsed = m.type == MetricType::kReal ? to_double(text, &v) : to_int(text, &count);
    if (!parsed || (m.type == MetricType::kInt && (count < INT32_MIN || count > INT32_MAX))) {
      *why = std::string("bad ") + m.name;
      return false;
    }
    set_metric_value(r, m.id, m.type == MetricType::kReal ? v : static_cast<double>(count));
  }
  return true;
}

}  // namespace

bool read_episodes_csv(const std::string& text, const std::string& source,
                       const std::vector<Episode>& plan, std::vector<EpisodeRow>* rows,
                       std::string* error, const std::atomic<bool>* stop) {
  rows->clear();
  const GridIndex index(plan);
  std::vector<char> seen(plan.size(), 0);
  std::array<int, kNumCols> pos;
  std::string_view all(text);
  int line_no = 0;
  std::size_t width = 0;
  std::string why;
  auto fail = [&](const std::string& msg) {
    *error = source + ":" + std::to_string(line_no) + ": " + msg;
    return false;
  };
  while (!all.empty()) {
    const std::size_t nl = all.find('\n');
    ++line_no;
    if (line_no % 4096 == 0 && stop && stop->load()) return fail("interrupted");
    if (nl == std::string_view::npos) return fail("last line is not terminated (truncated file?)");
    const std::vector<std::string_view> fields = split(all.substr(0, nl));
    all.remove_prefix(nl + 1);
    if (line_no == 1) {
      width = fields.size();
      if (!find_columns(fields, &pos, &why)) return fail(why);
      continue;
    }
    if (fields.size() != width)
      return fail("expected " + std::to_string(width) + " columns, found " +
                  std::to_string(fields.size()));
    const Row row{fields, pos};
    EpisodeRow out;
    if (!index.find(row, &out.id, &why)) return fail(why);
    const Episode& ep = plan[out.id];
    std::uint64_t seed;
    if (!to_int(row[kSeed], &seed)) return fail("bad seed");
    if (row[kTask] != ep.task || seed != ep.seed)
      return fail("task or seed differs from the spec's episode " + std::to_string(ep.id));
    if (seen[ep.id]) return fail("episode " + std::to_string(ep.id) + " appears twice");
    seen[ep.id] = 1;
    if (!read_result(row, &out.result, &why)) return fail(why);
    rows->push_back(out);
  }
  if (line_no == 0) return fail("empty file (no header)");
  return true;
}

}  // namespace vs
