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

// "a.b[2].c" as its segments, in one pass over the text. Controller names may hold a dot
// ("2.5d"): at the start of a segment, the longest registered law or entry of `entries` that
// spells the text up to a '.' or the end is taken as one key. Only names with a dot need a
// look, each compared once per segment, so the cost is the path's length times the length of
// those names (a 1,600-dot key was cubic: 18.6 s). False (with an error) on a bad index or an
// empty key.
bool split_key_path(Context* ctx, const std::string& path_text,
                    const std::vector<std::string>& entries, std::vector<PathSegment>* segs) {
  std::vector<std::string> dotted;
  std::vector<std::string> names = controller_names();
  names.insert(names.end(), entries.begin(), entries.end());
  for (std::string& n : names)
    if (n.find('.') != std::string::npos) dotted.push_back(std::move(n));
  for (size_t start = 0;;) {
    size_t end = path_text.find('.', start);
    if (end == std::string::npos) end = path_text.size();
    for (const std::string& n : dotted) {
      const size_t after = start + n.size();
      if (after > end && after <= path_text.size() && path_text.compare(start, n.size(), n) == 0 &&
          (after == path_text.size() || path_text[after] == '.'))
        end = after;  // the longest name wins
    }
    std::string key = path_text.substr(start, end - start);
    PathSegment seg;
    const size_t br = key.find('[');
    if (br != std::string::npos) {
      const std::string idx = key.substr(br + 1);
      char* stop = nullptr;
      const long v = std::strtol(idx.c_str(), &stop, 10);
      if (idx.empty() || stop == idx.c_str() || std::string(stop) != "]" || v < 0) {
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
    if (end == path_text.size()) return true;
    start = end + 1;
  }
}

// The path as the reader names it, e.g. "record[0].trial".
std::string canonical_path(const std::vector<PathSegment>& segs) {
  std::string canonical;
  for (const PathSegment& s : segs) {
    if (!canonical.empty()) canonical += '.';
    canonical += s.key;  // appended in place: linear in the path's length
    if (s.index >= 0) canonical += "[" + std::to_string(s.index) + "]";
  }
  return canonical;
}

// The path of the first `n` segments, for a message.
std::string walked_path(const std::vector<PathSegment>& segs, size_t n) {
  return canonical_path(std::vector<PathSegment>(segs.begin(), segs.begin() + n));
}

// `target` (the node the path names, maybe missing) with the elements of `value` after its
// own, for "key+=[...]"; `*first` is the index of the first. An undefined node if `value` is
// not a list or `target` is neither missing nor a list (with an error).
YAML::Node appended(Context* ctx, const YAML::Node& target, const std::string& canonical,
                    const YAML::Node& value, size_t* first) {
  if (!value.IsSequence()) {
    override_error(ctx, canonical, "'" + canonical + "+=' appends a list; the value is not one",
                   "key+=[element, ...], e.g. controllers+=[{name: x, python: \"x.py:X\"}]");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  if (target.IsDefined() && !target.IsNull() && !target.IsSequence()) {
    override_error(ctx, canonical, "cannot append to '" + canonical + "': it is not a list",
                   "a path naming a list");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  YAML::Node list = target.IsSequence() ? target : YAML::Node(YAML::NodeType::Sequence);
  *first = list.size();
  for (const YAML::Node& element : value) list.push_back(element);
  return list;
}

// Sets the node at `segs` to `value` (or, with `append`, appends the elements of the list
// `value` to the list there, made when missing; `*first_appended` is the index of the first),
// making the maps on the way that are missing. A list element must exist already. False (with
// an error) when the path cannot be walked.
bool set_at_path(Context* ctx, YAML::Node* root, const std::vector<PathSegment>& segs,
                 const std::string& canonical, const YAML::Node& value, bool append,
                 size_t* first_appended) {
  if (!root->IsMap()) *root = YAML::Node(YAML::NodeType::Map);
  YAML::Node node = *root;  // shares the document
  for (size_t i = 0; i < segs.size(); ++i) {
    const PathSegment& s = segs[i];
    if (!node.IsMap()) {
      override_error(ctx, canonical, "cannot set '" + canonical + "': '" + walked_path(segs, i) +
                     "' is not a map", "a path through maps");
      return false;
    }
    YAML::Node child = node[s.key];
    if (s.index >= 0 && (!child.IsSequence() || s.index >= static_cast<int>(child.size()))) {
      override_error(ctx, canonical, "cannot set '" + canonical + "': '" +
                     join(walked_path(segs, i), s.key) + "' has no element " +
                     std::to_string(s.index), "an index into an existing list");
      return false;
    }
    if (i + 1 == segs.size()) {  // the node the path names
      YAML::Node put = value;
      if (append) {
        put = appended(ctx, s.index < 0 ? child : YAML::Node(child[s.index]), canonical, value,
                       first_appended);
        if (!put.IsDefined()) return false;
      }
      if (s.index < 0) node[s.key] = put;
      else child[s.index] = put;
      return true;
    }
    if (s.index >= 0) {
      YAML::Node element = child[s.index];
      node.reset(element);
    } else {
      if (!child.IsDefined() || child.IsNull()) child = YAML::Node(YAML::NodeType::Map);
      node.reset(child);
    }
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
  // "key+=[...]" appends to the list at key.
  const bool append = arg[eq - 1] == '+';
  const std::string path_text = arg.substr(0, append ? eq - 1 : eq), value_text = arg.substr(eq + 1);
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
  size_t first = 0;
  if (!set_at_path(ctx, root, segs, canonical, value, append, &first)) return;
  if (!append) {
    ctx->overrides.push_back({canonical, static_cast<int>(eq) + 1});
    return;
  }
  // Each appended element is this argument's: its errors are positioned in the value.
  for (size_t k = 0; k < value.size(); ++k)
    ctx->overrides.push_back({index(canonical, first + k), static_cast<int>(eq) + 1});
}

}  // namespace vs::spec::detail
