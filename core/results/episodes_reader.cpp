#include "results/episodes_reader.h"

#include <charconv>
#include <cstdint>
#include <map>
#include <string_view>
#include <tuple>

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

using Key = std::tuple<std::string, double, int, double, int>;  // controller, magnitude, depth,
                                                                // sigma_px, trial

}  // namespace

bool read_episodes_csv(const std::string& text, const std::string& source,
                       const std::vector<Episode>& plan, std::vector<EpisodeRow>* rows,
                       std::string* error) {
  rows->clear();
  std::map<Key, std::int64_t> index;
  for (const Episode& e : plan)
    index.emplace(Key{e.controller, e.magnitude, static_cast<int>(e.depth), e.sigma_px, e.trial},
                  e.id);
  std::vector<char> seen(plan.size(), 0);

  // The identification columns and the outcome, then the metrics in table order.
  enum Col { kController, kTask, kMagnitude, kDepth, kSigma, kTrial, kSeed, kOutcome, kNumIdCols };
  static const char* const kIdNames[kNumIdCols] = {
      "controller", "task", "magnitude", "depth", "sigma_px", "trial", "seed", "outcome"};
  constexpr int kNumCols = kNumIdCols + kNumMetrics;
  auto column_name = [](int c) -> const char* {
    return c < kNumIdCols ? kIdNames[c] : metric_table()[c - kNumIdCols].name;
  };
  int pos[kNumCols];

  std::string_view all(text);
  int line_no = 0;
  std::size_t width = 0;
  auto fail = [&](const std::string& msg) {
    *error = source + ":" + std::to_string(line_no) + ": " + msg;
    return false;
  };
  while (!all.empty()) {
    const std::size_t nl = all.find('\n');
    if (nl == std::string_view::npos) {
      ++line_no;
      return fail("last line is not terminated (truncated file?)");
    }
    const std::string_view line = all.substr(0, nl);
    all.remove_prefix(nl + 1);
    ++line_no;
    const std::vector<std::string_view> cols = split(line);
    if (line_no == 1) {
      width = cols.size();
      for (int c = 0; c < kNumCols; ++c) {
        pos[c] = -1;
        for (std::size_t k = 0; k < cols.size(); ++k)
          if (cols[k] == column_name(c)) pos[c] = static_cast<int>(k);
        if (pos[c] < 0) return fail(std::string("no column '") + column_name(c) + "' in the header");
      }
      continue;
    }
    if (cols.size() != width)
      return fail("expected " + std::to_string(width) + " columns, found " +
                  std::to_string(cols.size()));
    auto col = [&](int c) { return cols[pos[c]]; };

    Key key;
    std::get<0>(key) = std::string(col(kController));
    DepthMode depth;
    if (!to_double(col(kMagnitude), &std::get<1>(key))) return fail("bad magnitude");
    if (!parse_depth_mode(std::string(col(kDepth)), &depth)) return fail("bad depth");
    std::get<2>(key) = static_cast<int>(depth);
    if (!to_double(col(kSigma), &std::get<3>(key))) return fail("bad sigma_px");
    if (!to_int(col(kTrial), &std::get<4>(key))) return fail("bad trial");
    const auto it = index.find(key);
    if (it == index.end())
      return fail("episode " + std::string(col(kController)) + " magnitude " +
                  std::string(col(kMagnitude)) + " depth " + std::string(col(kDepth)) +
                  " sigma_px " + std::string(col(kSigma)) + " trial " +
                  std::string(col(kTrial)) + " is not in the spec's grid");
    const Episode& ep = plan[it->second];
    std::uint64_t seed;
    if (!to_int(col(kSeed), &seed)) return fail("bad seed");
    if (col(kTask) != ep.task || seed != ep.seed)
      return fail("task or seed differs from the spec's episode " + std::to_string(ep.id));
    if (seen[ep.id]) return fail("episode " + std::to_string(ep.id) + " appears twice");
    seen[ep.id] = 1;

    EpisodeRow row;
    row.id = ep.id;
    EpisodeResult& r = row.result;
    if (!parse_outcome(std::string(col(kOutcome)), &r.outcome)) return fail("bad outcome");
    for (const MetricInfo& m : metric_table()) {
      const std::string_view text = col(kNumIdCols + static_cast<int>(m.id));
      double v = 0;
      std::int64_t count = 0;
      if (m.type == MetricType::kReal ? !to_double(text, &v) : !to_int(text, &count))
        return fail(std::string("bad ") + m.name);
      if (m.type == MetricType::kInt && (count < INT32_MIN || count > INT32_MAX))
        return fail(std::string("bad ") + m.name);
      set_metric_value(&r, m.id, m.type == MetricType::kReal ? v : static_cast<double>(count));
    }
    rows->push_back(row);
  }
  if (line_no == 0) return fail("empty file (no header)");
  return true;
}

}  // namespace vs
