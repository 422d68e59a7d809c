#include "results/manifest.h"

#include <cmath>

#include "results/results_dir.h"

namespace vs {

std::string spec_hash(const std::string& resolved_yaml, const std::vector<LawCode>& law_code) {
  if (law_code.empty()) return sha256_hex(resolved_yaml);
  std::string text = resolved_yaml;
  for (const LawCode& c : law_code) text += "law " + c.entry + " " + c.sha256 + "\n";
  return sha256_hex(text);
}

std::vector<std::array<double, 3>> manifest_target_points(const Target& target) {
  // The paper's square has no points of its own: its corners lie on the target frame's z = 0.
  TargetPoints P = target.points_target_m;
  if (P.cols() == 0) {
    P = target.all_points_goal();
    P.row(2).setZero();
  }
  std::vector<std::array<double, 3>> points(static_cast<std::size_t>(P.cols()));
  for (Eigen::Index i = 0; i < P.cols(); ++i) points[i] = {P(0, i), P(1, i), P(2, i)};
  return points;
}

std::string manifest_json(const Manifest& m) {
  nlohmann::json j;
  j["manifest_version"] = m.manifest_version;
  j["target"] = {{"points_m", m.target_points_m}};
  j["name"] = m.name;
  j["version"] = m.version;
  j["spec"] = m.spec;
  j["spec_sha256"] = m.spec_sha256;
  j["wall_s"] = m.wall_s;
  if (!m.law_code.empty()) {
    j["law_code"] = nlohmann::json::array();
    for (const LawCode& c : m.law_code)
      j["law_code"].push_back({{"entry", c.entry}, {"file", c.file}, {"sha256", c.sha256}});
  }
  j["files"] = m.files;
  if (!m.study.empty()) {
    j["study"] = m.study;
    j["calls"] = m.calls;
  } else {
    j["gains"] = m.gains;
    j["threads"] = m.threads;
    j["episodes"] = m.episodes;
    j["iterations"] = m.iterations;
    j["resumed_episodes"] = m.resumed_episodes;
    j["timings"] = {{"gain_tuning_s", m.timings.gain_tuning_s},
                    {"sweep_s", m.timings.sweep_s},
                    {"episodes_per_s", m.timings.episodes_per_s},
                    {"us_per_iteration_per_thread", m.timings.us_per_iteration_per_thread}};
  }
  if (m.shard)
    j["shard"] = {{"index", m.shard->index},
                  {"count", m.shard->count},
                  {"grid_episodes", m.shard->grid_episodes}};
  return j.dump(2) + "\n";
}

namespace {

bool is_sha256(const std::string& s) {
  return s.size() == 64 && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

// Fields read with their types checked: the first problem is kept in `why`.
struct Fields {
  const nlohmann::json& j;
  std::string why;

  const nlohmann::json* get(const char* key, bool required) {
    if (!j.contains(key)) {
      if (required && why.empty()) why = "no field '" + std::string(key) + "'";
      return nullptr;
    }
    return &j[key];
  }
  void wrong(const char* key, const char* type) {
    if (why.empty()) why = "'" + std::string(key) + "' is not " + type;
  }
  void str(const char* key, std::string* out, bool required = true) {
    if (const nlohmann::json* v = get(key, required)) {
      if (v->is_string()) *out = v->get<std::string>();
      else wrong(key, "a string");
    }
  }
  template <typename T>
  void integer(const char* key, T* out, bool required = true) {
    if (const nlohmann::json* v = get(key, required)) {
      if (v->is_number_integer() && v->get<std::int64_t>() >= 0) *out = v->get<T>();
      else wrong(key, "a count (an integer >= 0)");
    }
  }
  void number(const char* key, double* out, bool required = true) {
    if (const nlohmann::json* v = get(key, required)) {
      if (v->is_number()) *out = v->get<double>();
      else wrong(key, "a number");
    }
  }
};

// The fields every manifest has: who wrote it, of which spec, the files beside it.
void read_common(Fields* f, Manifest* out) {
  f->str("name", &out->name);
  f->str("version", &out->version);
  f->str("spec_sha256", &out->spec_sha256);
  f->str("study", &out->study, false);
  f->number("wall_s", &out->wall_s);
  if (const nlohmann::json* spec = f->get("spec", true)) {
    if (spec->is_object()) out->spec = *spec;
    else f->wrong("spec", "an object");
  }
  if (f->why.empty() && !is_sha256(out->spec_sha256)) f->why = "'spec_sha256' is not a sha256";
  if (const nlohmann::json* files = f->get("files", true)) {
    if (!files->is_object()) f->wrong("files", "an object");
    else
      for (const auto& [path, sha] : files->items()) {
        if (!sha.is_string() || !is_sha256(sha.get<std::string>())) {
          f->wrong("files", "a map of file to sha256");
          break;
        }
        out->files[path] = sha.get<std::string>();
      }
  }
}

// target.points_m: at least one point, each three finite numbers.
void read_target(Fields* f, Manifest* out) {
  const nlohmann::json* t = f->get("target", true);
  if (!t) return;
  const nlohmann::json* points =
      t->is_object() && t->contains("points_m") ? &(*t)["points_m"] : nullptr;
  bool good = points && points->is_array() && !points->empty();
  for (std::size_t i = 0; good && i < points->size(); ++i) {
    const nlohmann::json& p = (*points)[i];
    good = p.is_array() && p.size() == 3;
    for (std::size_t k = 0; good && k < 3; ++k)
      good = p[k].is_number() && std::isfinite(p[k].get<double>());
    if (good)
      out->target_points_m.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
  }
  if (!good) f->wrong("target", "{points_m: [[x, y, z], ...]} (metres)");
}

// law_code: the code from outside the core the spec names (optional).
void read_law_code(Fields* f, Manifest* out) {
  const nlohmann::json* laws = f->get("law_code", false);
  if (!laws) return;
  bool good = laws->is_array();
  for (std::size_t i = 0; good && i < laws->size(); ++i) {
    const nlohmann::json& c = (*laws)[i];
    good = c.is_object() && c.value("entry", nlohmann::json()).is_string() &&
           c.value("file", nlohmann::json()).is_string() &&
           is_sha256(c.value("sha256", std::string()));
    if (good)
      out->law_code.push_back({c["entry"].get<std::string>(), c["file"].get<std::string>(),
                               c["sha256"].get<std::string>()});
  }
  if (!good) f->wrong("law_code", "a list of {entry, file, sha256}");
}

// The fields of a sweep of episodes: gains, counts and timings.
void read_sweep_fields(Fields* f, Manifest* out) {
  if (const nlohmann::json* g = f->get("gains", true)) {
    if (g->is_object()) out->gains = *g;
    else f->wrong("gains", "an object");
  }
  f->integer("threads", &out->threads);
  f->integer("episodes", &out->episodes);
  f->integer("iterations", &out->iterations);
  f->integer("resumed_episodes", &out->resumed_episodes);
  const nlohmann::json* t = f->get("timings", true);
  if (!t) return;
  if (!t->is_object()) {
    f->wrong("timings", "an object");
    return;
  }
  Fields tf{*t, ""};
  tf.number("gain_tuning_s", &out->timings.gain_tuning_s);
  tf.number("sweep_s", &out->timings.sweep_s);
  tf.number("episodes_per_s", &out->timings.episodes_per_s);
  tf.number("us_per_iteration_per_thread", &out->timings.us_per_iteration_per_thread);
  if (f->why.empty() && !tf.why.empty()) f->why = "timings: " + tf.why;
}

// shard: set in a shard's folder only.
void read_shard(Fields* f, Manifest* out) {
  const nlohmann::json* sh = f->get("shard", false);
  if (!sh) return;
  if (!sh->is_object()) {
    f->wrong("shard", "an object");
    return;
  }
  Manifest::Shard s;
  Fields sf{*sh, ""};
  sf.integer("index", &s.index);
  sf.integer("count", &s.count);
  sf.integer("grid_episodes", &s.grid_episodes);
  if (f->why.empty() && !sf.why.empty()) f->why = "shard: " + sf.why;
  out->shard = s;
}

}  // namespace

bool read_manifest(const std::string& text, const std::string& label, Manifest* out,
                   std::string* error) {
  *out = Manifest();
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  auto fail = [&](const std::string& why) {
    *error = label + ": " + why;
    *out = Manifest();
    return false;
  };
  if (j.is_discarded()) return fail("not valid JSON");
  if (!j.is_object()) return fail("malformed: not a JSON object");
  if (!j.contains("manifest_version"))
    return fail("no manifest_version (written by a vsrun older than manifest format " +
                std::to_string(Manifest::kFormatVersion) + "; rerun it with this vsrun)");
  if (!j["manifest_version"].is_number_integer() ||
      j["manifest_version"].get<std::int64_t>() != Manifest::kFormatVersion)
    return fail("manifest_version " + j["manifest_version"].dump() + ", this vsrun reads " +
                std::to_string(Manifest::kFormatVersion));
  Fields f{j, ""};
  read_common(&f, out);
  read_law_code(&f, out);
  read_target(&f, out);
  if (out->study.empty()) read_sweep_fields(&f, out);
  else f.integer("calls", &out->calls);
  read_shard(&f, out);
  if (!f.why.empty()) return fail("malformed: " + f.why);
  return true;
}

}  // namespace vs
