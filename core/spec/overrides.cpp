#include "spec/overrides.h"

#include <cstdlib>
#include <string>
#include <vector>

#include "control/controller.h"

namespace vs::spec::detail {

namespace {

struct PathSegment {
  std::string key;
  int index = -1;  // >= 0: a list element of key
};

// The names the document's controllers: entries give themselves ({name: ...}).
std::vector<std::string> entry_names(const YAML::Node& root) {
  std::vector<std::string> names;
  if (!root.IsMap()) return names;
  const YAML::Node list = root["controllers"];
  if (!list.IsDefined() || !list.IsSequence()) return names;  // a missing key: an invalid node
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    if (e.IsMap() && e["name"] && e["name"].IsScalar()) names.push_back(e["name"].Scalar());
  }
  return names;
}

// An error of the --set argument itself, at its first character.
void override_error(Context* ctx, const std::string& key_path, std::string message,
                    std::string expected, int line = 1, int column = 1) {
  SpecError e;
  e.file = "--set";
  e.line = line;
  e.column = column;
  e.key_path = key_path;
  e.message = std::move(message);
  e.expected = std::move(expected);
  ctx->errors.push_back(std::move(e));
}

// "a.b[2].c" as its segments. Controller names may hold a dot ("2.5d"): a segment joined with
// the next one(s) is taken as one key when that names a registered law or one of `entries`.
// False (with an error) on a bad index or an empty key.
bool split_key_path(Context* ctx, const std::string& path_text,
                    const std::vector<std::string>& entries, std::vector<PathSegment>* segs) {
  std::vector<std::string> parts;
  {
    std::string cur;
    for (char c : path_text) {
      if (c == '.') {
        parts.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    parts.push_back(cur);
  }
  std::vector<std::string> controllers = controller_names();
  controllers.insert(controllers.end(), entries.begin(), entries.end());
  for (size_t i = 0; i < parts.size(); ++i) {
    std::string key = parts[i];
    for (size_t j = i + 1; j < parts.size(); ++j) {
      std::string joined = key;
      for (size_t k = i + 1; k <= j; ++k) joined += "." + parts[k];
      if (std::find(controllers.begin(), controllers.end(), joined) != controllers.end()) {
        key = joined;
        i = j;
      }
    }
    PathSegment seg;
    const size_t br = key.find('[');
    if (br != std::string::npos) {
      const std::string idx = key.substr(br + 1);
      char* end = nullptr;
      const long v = std::strtol(idx.c_str(), &end, 10);
      if (idx.empty() || end == idx.c_str() || std::string(end) != "]" || v < 0) {
        override_error(ctx, path_text, "bad list index in '" + path_text + "'",
                       "key[N] with N >= 0");
        return false;
      }
      if (v > kMaxGridValues) {  // no list in a spec is longer
        override_error(ctx, path_text, "list index " + idx.substr(0, idx.size() - 1) + " in '" +
                       path_text + "' is past the end of any list",
                       "an index into an existing list");
        return false;
      }
      seg.index = static_cast<int>(v);
      key = key.substr(0, br);
    }
    if (key.empty()) {
      override_error(ctx, path_text, "empty key in '" + path_text + "'",
                     "key.path=value, e.g. noise.trials=10");
      return false;
    }
    seg.key = key;
    segs->push_back(seg);
  }
  return true;
}

// The path as the reader names it, e.g. "record[0].trial".
std::string canonical_path(const std::vector<PathSegment>& segs) {
  std::string canonical;
  for (const PathSegment& s : segs) {
    canonical = join(canonical, s.key);
    if (s.index >= 0) canonical = index(canonical, s.index);
  }
  return canonical;
}

// Sets the node at `segs` to `value`, making the maps on the way that are missing. A list
// element must exist already. False (with an error) when the path cannot be walked.
bool set_at_path(Context* ctx, YAML::Node* root, const std::vector<PathSegment>& segs,
                 const std::string& canonical, const YAML::Node& value) {
  if (!root->IsMap()) *root = YAML::Node(YAML::NodeType::Map);
  YAML::Node node = *root;  // shares the document
  std::string walked;
  for (size_t i = 0; i < segs.size(); ++i) {
    const PathSegment& s = segs[i];
    const bool last = i + 1 == segs.size();
    if (!node.IsMap()) {
      override_error(ctx, canonical, "cannot set '" + canonical + "': '" + walked +
                     "' is not a map", "a path through maps");
      return false;
    }
    walked = join(walked, s.key);
    if (s.index < 0) {
      if (last) {
        node[s.key] = value;
        break;
      }
      YAML::Node child = node[s.key];
      if (!child.IsDefined() || child.IsNull()) child = YAML::Node(YAML::NodeType::Map);
      node.reset(child);
      continue;
    }
    YAML::Node list = node[s.key];
    if (!list.IsSequence() || s.index >= static_cast<int>(list.size())) {
      override_error(ctx, canonical, "cannot set '" + canonical + "': '" + walked +
                     "' has no element " + std::to_string(s.index),
                     "an index into an existing list");
      return false;
    }
    walked = index(walked, s.index);
    if (last) {
      list[s.index] = value;
      break;
    }
    YAML::Node child = list[s.index];
    node.reset(child);
  }
  return true;
}

}  // namespace

void apply_override(Context* ctx, YAML::Node* root, const std::string& arg) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    override_error(ctx, "", "'" + arg + "' is not key.path=value",
                   "key.path=value, e.g. noise.trials=10");
    return;
  }
  const std::string path_text = arg.substr(0, eq), value_text = arg.substr(eq + 1);
  std::vector<PathSegment> segs;
  if (!split_key_path(ctx, path_text, entry_names(*root), &segs)) return;
  const std::string canonical = canonical_path(segs);
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::ParserException& ex) {
    // Positioned in the argument: the value starts after "key.path=".
    override_error(ctx, canonical, "YAML syntax error in the value: " + ex.msg, "a YAML value",
                   ex.mark.line + 1, static_cast<int>(eq) + 1 + ex.mark.column + 1);
    return;
  }
  if (!set_at_path(ctx, root, segs, canonical, value)) return;
  ctx->overrides.push_back({canonical, static_cast<int>(eq) + 1});
}

}  // namespace vs::spec::detail
