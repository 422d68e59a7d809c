// Where a spec's errors go while it is read, and where each key path was in the YAML: the
// reading context spec_yaml.cpp and the --set overrides (spec/overrides.h) share. Internal to
// the spec module: the public front door is spec/spec_yaml.h.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "spec/did_you_mean.h"
#include "spec/spec_yaml.h"

namespace vs::spec::detail {

// The longest list a spec may hold (grids, selections; a --set index beyond it is refused).
inline constexpr int kMaxGridValues = 1000000;

// Key paths name a node: "noise.trials", "record[0].trial"; "" is the document.
struct Override {
  std::string path;  // canonical key path, e.g. "noise.trials" or "record[0].trial"
  int offset;        // characters before the value in "key.path=value"
};

inline bool path_within(const std::string& path, const std::string& prefix) {
  if (path.compare(0, prefix.size(), prefix) != 0) return false;
  return path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
}

inline std::string parent_path(const std::string& path) {
  const size_t dot = path.find_last_of(".[");
  return dot == std::string::npos ? std::string() : path.substr(0, dot);
}

inline std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

inline std::string index(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

class Context {
 public:
  std::string file;
  std::vector<SpecError> errors;
  std::vector<Override> overrides;
  std::map<std::string, YAML::Mark> marks;  // path -> mark of the node the path names
  // Errors counted but not kept: they sort after kMaxErrors others (Reader::finish).
  std::size_t unreported_errors = 0;
  // controllers[i].options of each law entry, read over the spec-wide options once those are
  // read (resolve_entry_options).
  std::map<size_t, YAML::Node> entry_options;
  // gains keys that are no registered law: entry names, checked once the entries are known.
  std::map<std::string, YAML::Mark> gains_entry_keys;
  // The keys that only another kind of their section has (plant.frame_period_s on the
  // kinematic plant, controllers in a homography study): path -> the key that chooses the kind
  // (as its map and as the spec name it: "kind" and "plant.kind", or "study" twice) and the
  // kind that has the key. Set from the other kinds' visitors (note_other_kind_keys), reported
  // by Reader::finish.
  struct KindOnly {
    std::string chooser, chooser_path, kind;
  };
  std::map<std::string, KindOnly> kind_only;

  // File, 1-based line and column of the node at `path` with mark `m`.
  void locate(const std::string& path, const YAML::Mark& m, SpecError* e) const {
    const bool has_mark = !m.is_null() && m.line >= 0;
    const Override* ov = nullptr;
    for (const Override& o : overrides)
      if (path_within(path, o.path)) ov = &o;  // the last --set of a path wins, as applied
    // A node without a position in or under a map a --set created (`--set target.circle.n=5`
    // or `--set target.circle.radius_m=0.1` in a spec without target:, whose errors are at
    // target.circle and target.circle.n): that --set, at its start.
    const Override* creator = nullptr;
    if (!ov && !has_mark)
      for (std::string p = path; !p.empty() && !creator; p = parent_path(p))
        for (const Override& o : overrides)
          if (path_within(o.path, p)) creator = &o;
    if (creator) {
      e->file = "--set";
      e->line = 1;
      e->column = 1;
    } else if (ov) {
      e->file = "--set";
      e->line = has_mark ? m.line + 1 : 1;
      e->column = has_mark ? ov->offset + m.column + 1 : 1;
    } else {
      e->file = file;
      e->line = has_mark ? m.line + 1 : 1;
      e->column = has_mark ? m.column + 1 : 1;
    }
  }

  void error(const std::string& path, const YAML::Mark& m, std::string message,
             std::string expected = "") {
    SpecError e;
    e.key_path = path;
    e.message = std::move(message);
    e.expected = std::move(expected);
    locate(path, m, &e);
    errors.push_back(std::move(e));
  }

  // An error at a path read earlier: positioned at that path's node, or its closest parent's.
  void error_at(const std::string& path, std::string message, std::string expected = "") {
    std::string p = path;
    for (;;) {
      auto it = marks.find(p);
      if (it != marks.end()) return error(path, it->second, std::move(message), std::move(expected));
      if (p.empty()) break;
      p = parent_path(p);
    }
    error(path, YAML::Mark::null_mark(), std::move(message), std::move(expected));
  }

  bool present(const std::string& path) const { return marks.count(path) != 0; }
};

// What an error says was expected: "one of: a, b, c"; and "unknown key 'x', did you mean 'y'?".
inline std::string list_names(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}
inline std::string one_of(const std::vector<std::string>& names) {
  return "one of: " + list_names(names);
}
inline std::string unknown_value(const std::string& what, const std::string& word,
                                 const std::vector<std::string>& names) {
  std::string m = "unknown " + what + " '" + word + "'";
  const std::string near = did_you_mean(word, names);
  if (!near.empty()) m += ", did you mean '" + near + "'?";
  return m;
}

}  // namespace vs::spec::detail
