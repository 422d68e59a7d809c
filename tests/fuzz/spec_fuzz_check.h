// The contract of the spec front door (core/spec/spec_yaml.h), checked on one input. Shared by
// the libFuzzer target (spec_fuzz.cpp) and the unit test that replays every seed and every kept
// crash input (tests/unit/spec_fuzz_regressions_test.cpp).
//
// The contract: YAML text in, and either a valid spec or clean errors out --
//   - parse_spec_string never throws, and sets the spec if and only if there are no errors;
//   - every error has a message and a printable str();
//   - a valid spec holds only finite numbers and a non-empty grid;
//   - its resolved form (to_yaml_string) reads back to the same spec: the YAML of the second
//     reading is byte-identical to the first; to_json() does not throw and dumps;
//   - the grid has at most 1e7 episodes (it is expanded in memory), and expands (make_plan)
//     without throwing when it is small enough to expand here.
#pragma once

#include <cmath>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "spec/spec_yaml.h"
#include "sweep/sweep.h"

namespace vs::fuzz {

// Leading lines "#set key.path=value" of an input become --set overrides (they are YAML
// comments, so the rest of the text reads the same with or without them).
inline std::vector<std::string> overrides_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (text.compare(pos, 5, "#set ") == 0 && out.size() < 8) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    out.push_back(text.substr(pos + 5, end - pos - 5));
    pos = end + 1;
    if (pos >= text.size()) break;
  }
  return out;
}

inline bool all_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& e : j)
      if (!all_finite(e)) return false;
  return true;
}

inline std::string errors_text(const spec::ParseResult& r) {
  std::string s;
  for (const auto& e : r.errors) s += "\n  " + e.str();
  return s;
}

// Episodes the grid of `s` expands to (as a double: the product may be huge).
inline double grid_size(const spec::Spec& s) {
  if (!s.is_servo()) return 0;  // the homography study runs no episodes
  return static_cast<double>(s.servo().controllers.size()) * s.task.magnitudes.values.size() *
         s.servo().depth.size() * s.noise.sigma_px.values.size() * s.noise.trials;
}

// "" when `text` is handled as the contract says, else what went wrong.
inline std::string check_spec_input(const std::string& text) {
  try {
    const std::vector<std::string> overrides = overrides_of(text);
    const spec::ParseResult r = spec::parse_spec_string(text, "fuzz.yaml", overrides);
    if (r.spec.has_value() == !r.errors.empty())
      return "the spec is " + std::string(r.spec ? "set" : "unset") + " with " +
             std::to_string(r.errors.size()) + " errors";
    for (const auto& e : r.errors)
      if (e.message.empty() || e.str().empty()) return "an error without a message";
    if (!r.spec) return "";
    const spec::Spec& s = *r.spec;

    const nlohmann::json j = spec::to_json(s);
    (void)j.dump();
    if (!all_finite(j)) return "a valid spec holds a non-finite number: " + j.dump();
    // The homography study has no controllers and no depth estimates: its grid is the rest.
    const bool servo = s.is_servo();
    if ((servo && (s.servo().controllers.empty() || s.servo().depth.empty())) ||
        s.task.magnitudes.values.empty() || s.noise.sigma_px.values.empty() || s.noise.trials < 1)
      return "a valid spec has an empty grid axis";

    const std::string y1 = spec::to_yaml_string(s);
    const spec::ParseResult r2 = spec::parse_spec_string(y1, "resolved.yaml");
    if (!r2.spec) return "the resolved spec does not read back:" + errors_text(r2) + "\n" + y1;
    const std::string y2 = spec::to_yaml_string(*r2.spec);
    if (y1 != y2) return "the resolved spec reads back different:\n" + y1 + "---\n" + y2;

    if (grid_size(s) > 1e7) return "a valid spec has a grid of " + std::to_string(grid_size(s));
    if (servo && grid_size(s) <= 2000) {
      const SweepPlan plan = make_plan(s);
      if (static_cast<double>(plan.episodes.size()) != grid_size(s))
        return "make_plan expanded " + std::to_string(plan.episodes.size()) + " episodes";
    }
    return "";
  } catch (const std::exception& e) {
    return std::string("exception escaped: ") + e.what();
  } catch (...) {
    return "a non-standard exception escaped";
  }
}

}  // namespace vs::fuzz
