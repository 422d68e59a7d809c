// Suite files and --law arguments (suite.h).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "control/controller.h"
#include "results/results_dir.h"
#include "spec/did_you_mean.h"
#include "suite.h"

namespace fs = std::filesystem;

namespace vs::cli {
namespace {

// "file:line:column: key: what (expected)", as spec errors are written.
std::string at(const std::string& file, const YAML::Mark& m, const std::string& key,
               const std::string& what, const std::string& expected) {
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": " +
         key + ": " + what + (expected.empty() ? "" : " (expected " + expected + ")");
}

bool read_text(const std::string& path, std::string* text, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot read";
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

// A list of --set strings at `key`; false (with the error) when it is not one.
bool read_sets(const std::string& file, const YAML::Node& n, const std::string& key,
               std::vector<std::string>* out, std::vector<std::string>* errors) {
  if (!n.IsSequence()) {
    errors->push_back(at(file, n.Mark(), key, "not a list", "a list of key.path=value overrides"));
    return false;
  }
  bool ok = true;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (!n[i].IsScalar() || n[i].Scalar().find('=') == std::string::npos) {
      errors->push_back(at(file, n[i].Mark(), k, "not an override", "key.path=value, as vsrun --set"));
      ok = false;
      continue;
    }
    out->push_back(n[i].Scalar());
  }
  return ok;
}

bool read_header(const std::string& file, const YAML::Node& h, Suite* out,
                 std::vector<std::string>* errors) {
  if (!h || !h.IsMap()) {
    errors->push_back(at(file, h ? h.Mark() : YAML::Mark(), "suite",
                         h ? "not a map" : "missing (this is no suite file)", "{name, version}"));
    return false;
  }
  bool ok = true;
  for (auto it = h.begin(); it != h.end(); ++it) {
    const std::string k = it->first.as<std::string>("");
    if (k != "name" && k != "version") {
      errors->push_back(at(file, it->first.Mark(), "suite." + k, "unknown key", "name or version"));
      ok = false;
    }
  }
  const std::string stem = fs::path(file).stem().string();
  if (!h["name"] || !h["name"].IsScalar() || h["name"].Scalar() != stem) {
    errors->push_back(at(file, h["name"] ? h["name"].Mark() : h.Mark(), "suite.name",
                         h["name"] ? "'" + h["name"].as<std::string>("?") + "' is not the file's name"
                                   : "missing",
                         "'" + stem + "', the file's name"));
    ok = false;
  } else {
    out->name = stem;
  }
  const YAML::Node v = h["version"];
  int version = 0;
  if (!v || !v.IsScalar() || !YAML::convert<int>::decode(v, version) || version < 1) {
    errors->push_back(at(file, v ? v.Mark() : h.Mark(), "suite.version", v ? "not a version" : "missing",
                         "an integer >= 1"));
    ok = false;
  }
  out->version = version;
  return ok;
}

bool read_run(const std::string& file, const YAML::Node& r, std::size_t i, SuiteRun* out,
              std::vector<std::string>* errors) {
  const std::string key = "runs[" + std::to_string(i) + "]";
  out->where = file + ":" + std::to_string(r.Mark().line + 1) + ":" + std::to_string(r.Mark().column + 1);
  if (!r.IsMap()) {
    errors->push_back(at(file, r.Mark(), key, "not a map", "{spec, set}"));
    return false;
  }
  bool ok = true;
  for (auto it = r.begin(); it != r.end(); ++it) {
    const std::string k = it->first.as<std::string>("");
    if (k == "spec") {
      if (!it->second.IsScalar() || it->second.Scalar().empty()) {
        errors->push_back(at(file, it->second.Mark(), key + ".spec", "not a path", "a spec file"));
        ok = false;
        continue;
      }
      out->spec = it->second.Scalar();
      out->spec_path = (fs::path(file).parent_path() / out->spec).lexically_normal().string();
      std::error_code ec;
      if (!fs::is_regular_file(out->spec_path, ec)) {
        errors->push_back(at(file, it->second.Mark(), key + ".spec", "no such file: " + out->spec_path,
                             "a spec file, relative to the suite file"));
        ok = false;
      }
    } else if (k == "set") {
      ok = read_sets(file, it->second, key + ".set", &out->sets, errors) && ok;
    } else {
      errors->push_back(at(file, it->first.Mark(), key + "." + k, "unknown key", "spec or set"));
      ok = false;
    }
  }
  if (out->spec.empty() && ok) {
    errors->push_back(at(file, r.Mark(), key + ".spec", "missing", "a spec file"));
    ok = false;
  }
  return ok;
}

bool read_controllers_mode(const std::string& file, const YAML::Node& n, Suite* out,
                           std::vector<std::string>* errors) {
  if (n.IsScalar() && (n.Scalar() == "builtin" || n.Scalar() == "spec")) {
    out->spec_controllers = n.Scalar() == "spec";
    return true;
  }
  errors->push_back(at(file, n.Mark(), "controllers", "not a mode", "builtin or spec"));
  return false;
}

}  // namespace

bool read_suite(const std::string& path, Suite* out, std::vector<std::string>* errors) {
  out->file = path;
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    errors->push_back(path + ": cannot read");
    return false;
  } catch (const YAML::Exception& e) {
    errors->push_back(at(path, e.mark, "(document)", e.msg, "YAML"));
    return false;
  }
  if (!doc.IsMap()) {
    errors->push_back(at(path, doc.Mark(), "(document)", "not a map", "a suite: {suite, runs, ...}"));
    return false;
  }
  bool ok = read_header(path, doc["suite"], out, errors);
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const std::string k = it->first.as<std::string>("");
    const YAML::Node v = it->second;
    if (k == "suite") continue;
    if (k == "description" && v.IsScalar()) {
      out->description = v.Scalar();
    } else if (k == "controllers") {
      ok = read_controllers_mode(path, v, out, errors) && ok;
    } else if (k == "set") {
      ok = read_sets(path, v, "set", &out->sets, errors) && ok;
    } else if (k == "runs") {
      if (!v.IsSequence() || v.size() == 0) {
        errors->push_back(at(path, v.Mark(), "runs", "not a list of runs", "[{spec, set}, ...]"));
        ok = false;
        continue;
      }
      for (std::size_t i = 0; i < v.size(); ++i) {
        SuiteRun r;
        if (read_run(path, v[i], i, &r, errors)) out->runs.push_back(std::move(r));
        else ok = false;
      }
    } else {
      const std::string near =
          spec::did_you_mean(k, {"suite", "description", "controllers", "set", "runs"});
      errors->push_back(at(path, it->first.Mark(), k, "unknown key" + (near.empty() ? "" : " (did you mean '" + near + "'?)"),
                           "suite, description, controllers, set or runs"));
      ok = false;
    }
  }
  if (ok && out->runs.empty()) {
    errors->push_back(at(path, doc.Mark(), "runs", "missing", "a list of runs"));
    ok = false;
  }
  return ok;
}

bool suite_digest(const Suite& s, std::string* hex, std::string* error) {
  std::string all, text;
  if (!read_text(s.file, &text, error)) return false;
  all += "suite " + std::to_string(text.size()) + "\n" + text;
  for (const SuiteRun& r : s.runs) {
    if (!read_text(r.spec_path, &text, error)) return false;
    all += "spec " + r.spec + " " + std::to_string(text.size()) + "\n" + text;
  }
  *hex = sha256_hex(all);
  return true;
}

std::string stored_suite_digest(const std::string& digests_file, const std::string& name,
                                int version) {
  std::ifstream in(digests_file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    std::string n, sha;
    int v = 0;
    if (f >> n >> v >> sha && n == name && v == version) return sha;
  }
  return "";
}

namespace {

bool valid_entry_name(const std::string& n) {
  if (n.empty()) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) return false;
  return true;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// One --law text; false with the reason.
bool parse_law(const std::string& text, LawArg* law, std::string* error) {
  const std::vector<std::string> builtins = controller_names();
  law->given = text;
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    if (std::find(builtins.begin(), builtins.end(), text) == builtins.end()) {
      const std::string near = spec::did_you_mean(text, builtins);
      *error = "--law " + text + ": no built-in law '" + text + "'" +
               (near.empty() ? "" : " (did you mean '" + near + "'?)") +
               "; give a built-in law, name=<built-in law>, name=file.py:Class or name=lib.so";
      return false;
    }
    law->kind = LawArg::Kind::kBuiltin;
    law->name = law->target = text;
    return true;
  }
  law->name = text.substr(0, eq);
  const std::string what = text.substr(eq + 1);
  if (!valid_entry_name(law->name)) {
    *error = "--law " + text + ": '" + law->name + "' is no controller name (letters, digits, _ . -)";
    return false;
  }
  if (std::find(builtins.begin(), builtins.end(), law->name) != builtins.end()) {
    *error = "--law " + text + ": '" + law->name + "' is a built-in law's name; every suite runs the "
             "built-in laws: give the variant a name of its own";
    return false;
  }
  std::error_code ec;
  if (std::find(builtins.begin(), builtins.end(), what) != builtins.end()) {
    law->kind = LawArg::Kind::kVariant;
    law->target = what;
  } else if (const auto colon = what.rfind(':'); colon != std::string::npos &&
                                                  ends_with(what.substr(0, colon), ".py")) {
    const std::string file = what.substr(0, colon);
    if (!fs::is_regular_file(file, ec)) {
      *error = "--law " + text + ": no such file " + file;
      return false;
    }
    law->kind = LawArg::Kind::kPython;
    law->target = fs::absolute(file).lexically_normal().string() + what.substr(colon);
  } else if (ends_with(what, ".so") || what.find(".so.") != std::string::npos) {
    if (!fs::is_regular_file(what, ec)) {
      *error = "--law " + text + ": no such file " + what;
      return false;
    }
    law->kind = LawArg::Kind::kPlugin;
    law->target = fs::absolute(what).lexically_normal().string();
  } else {
    const std::string near = spec::did_you_mean(what, builtins);
    *error = "--law " + text + ": '" + what + "' is no built-in law" +
             (near.empty() ? "" : " (did you mean '" + near + "'?)") +
             ", Python class (file.py:Class) or plugin (lib.so)";
    return false;
  }
  return true;
}

}  // namespace

bool parse_law_args(const std::vector<std::string>& laws, const std::vector<std::string>& options,
                    std::vector<LawArg>* out, std::vector<std::string>* errors) {
  std::set<std::string> names;
  for (const std::string& t : laws) {
    LawArg law;
    std::string err;
    if (!parse_law(t, &law, &err)) {
      errors->push_back(err);
      continue;
    }
    if (!names.insert(law.name).second) {
      errors->push_back("--law " + t + ": '" + law.name + "' is given twice");
      continue;
    }
    out->push_back(std::move(law));
  }
  for (const std::string& o : options) {
    const auto dot = o.find('.'), eq = o.find('=');
    if (dot == std::string::npos || eq == std::string::npos || dot > eq || dot == 0 || eq == dot + 1) {
      errors->push_back("--option " + o + ": expected name.key=value (name a law given with --law)");
      continue;
    }
    const std::string name = o.substr(0, dot);
    auto it = std::find_if(out->begin(), out->end(), [&](const LawArg& l) { return l.name == name; });
    if (it == out->end()) {
      errors->push_back("--option " + o + ": no law '" + name + "' given with --law");
      continue;
    }
    if (it->kind == LawArg::Kind::kBuiltin) {
      errors->push_back("--option " + o + ": '" + name + "' is the built-in law as it is; give a "
                        "variant its options: --law my" + name + "=" + name + " --option my" + name +
                        "." + o.substr(dot + 1, eq - dot - 1) + "=...");
      continue;
    }
    it->options.emplace_back(o.substr(dot + 1, eq - dot - 1), o.substr(eq + 1));
  }
  return errors->empty();
}

bool suite_controllers(const Suite& s, const SuiteRun& r, const std::vector<LawArg>& laws,
                       std::string* flow, std::string* error) {
  YAML::Node list(YAML::NodeType::Sequence);
  if (s.spec_controllers) {
    YAML::Node spec;
    try {
      spec = YAML::LoadFile(r.spec_path);
    } catch (const YAML::Exception& e) {
      *error = r.spec_path + ": " + e.msg;
      return false;
    }
    if (!spec["controllers"] || !spec["controllers"].IsSequence()) {
      *error = r.spec_path + ": no list of controllers to run the laws beside";
      return false;
    }
    list = YAML::Clone(spec["controllers"]);
  } else {
    for (const std::string& b : controller_names()) list.push_back(b);
  }
  for (const LawArg& l : laws) {
    if (l.kind == LawArg::Kind::kBuiltin) continue;  // runs already
    YAML::Node e(YAML::NodeType::Map);
    e["name"] = l.name;
    const char* key = l.kind == LawArg::Kind::kVariant ? "law"
                      : l.kind == LawArg::Kind::kPython ? "python" : "plugin";
    e[key] = l.target;
    if (!l.options.empty()) {
      YAML::Node opts(YAML::NodeType::Map);
      for (const auto& [k, v] : l.options) {
        try {
          opts[k] = YAML::Load(v);
        } catch (const YAML::Exception& ex) {
          *error = "--option " + l.name + "." + k + "=" + v + ": not a YAML value (" + ex.msg + ")";
          return false;
        }
      }
      e["options"] = opts;
    }
    list.push_back(e);
  }
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out << list;
  *flow = out.c_str();
  return true;
}

}  // namespace vs::cli
