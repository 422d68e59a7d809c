#include "sweep/merge.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "results/episodes_reader.h"
#include "results/journal.h"
#include "results/results_dir.h"
#include "results/tables.h"
#include "spec/spec_yaml.h"
#include "sweep/shard.h"
#include "sweep/sweep.h"

namespace fs = std::filesystem;

namespace vs {

namespace {

// Shard files are read as regular files only, never through a link.
bool read_file(const fs::path& p, std::string* out) {
  std::string ignored;
  return read_regular_file(p.string(), out, &ignored);
}

std::string join(const std::vector<std::string>& v, std::size_t max_items = 8) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < max_items; ++i) s += (i ? ", " : "") + v[i];
  if (v.size() > max_items) s += ", ... (" + std::to_string(v.size()) + " in all)";
  return s;
}

struct ShardFiles {
  Shard shard;
  std::string label;  // "shards/K-of-N"
  fs::path dir;
  nlohmann::json manifest;
  std::string resolved;
  std::string episodes;
};

}  // namespace

namespace {

bool merge_shards_impl(const std::string& results_folder, MergedFiles* out, std::string* error) {
  const fs::path root(results_folder);
  const fs::path shards_dir = root / "shards";
  auto fail = [&](const std::string& msg) {
    *error = "merge " + root.string() + ": " + msg;
    return false;
  };
  std::error_code ec;
  if (!fs::is_directory(shards_dir, ec))
    return fail("no shards/ folder (run `vsrun SPEC --shard K/N` for every K first)");

  // Which shard folders are there. Hidden entries are the staging folders of shards still
  // running (results/results_dir.h), which are not shards yet.
  static const std::regex kShardName("([0-9]+)-of-([0-9]+)");
  std::map<int, std::set<int>> by_count;  // N -> {K}
  for (const auto& entry : fs::directory_iterator(shards_dir, ec)) {
    const std::string f = entry.path().filename().string();
    if (f.empty() || f[0] == '.') continue;
    std::smatch m;
    if (!entry.is_directory() || !std::regex_match(f, m, kShardName))
      return fail("shards/" + f + " is not a shard folder (expected K-of-N)");
    const long k = std::stol(m[1]), n = std::stol(m[2]);
    if (k < 1 || n < 1 || k > n || n > 1000000)
      return fail("shards/" + f + ": not a valid shard (need 1 <= K <= N)");
    by_count[static_cast<int>(n)].insert(static_cast<int>(k));
  }
  if (ec) return fail("cannot list shards/: " + ec.message());
  if (by_count.empty()) return fail("shards/ holds no finished shard");
  if (by_count.size() > 1) {
    std::vector<std::string> counts;
    for (const auto& [n, ks] : by_count)
      counts.push_back("N=" + std::to_string(n) + " (" + std::to_string(ks.size()) + " shards)");
    return fail("shards of more than one sharding: " + join(counts) +
                "; remove the folders of the one you do not want");
  }
  const int n_shards = by_count.begin()->first;
  const std::set<int>& present = by_count.begin()->second;
  std::vector<std::string> missing;
  for (int k = 1; k <= n_shards; ++k)
    if (!present.count(k)) missing.push_back(std::to_string(k) + "-of-" + std::to_string(n_shards));
  if (!missing.empty())
    return fail("missing " + std::to_string(missing.size()) + " of " + std::to_string(n_shards) +
                " shards: " + join(missing) + " (still running, failed, or not started?)");

  // Read every shard's files and check that they belong together.
  std::vector<ShardFiles> shards;
  for (int k = 1; k <= n_shards; ++k) {
    ShardFiles s;
    s.shard.index = k;
    s.shard.count = n_shards;
    s.label = "shards/" + s.shard.folder();
    s.dir = shards_dir / s.shard.folder();
    std::string text;
    if (!read_file(s.dir / "manifest.json", &text))
      return fail(s.label + ": no manifest.json (not a finished shard)");
    s.manifest = nlohmann::json::parse(text, nullptr, false);
    if (s.manifest.is_discarded() || !s.manifest.is_object())
      return fail(s.label + "/manifest.json: not valid JSON");
    if (!read_file(s.dir / "resolved_spec.yaml", &s.resolved))
      return fail(s.label + ": no resolved_spec.yaml");
    if (!read_file(s.dir / "episodes.csv", &s.episodes)) return fail(s.label + ": no episodes.csv");
    const nlohmann::json& sh = s.manifest.value("shard", nlohmann::json());
    if (!sh.is_object() || sh.value("index", -1) != k || sh.value("count", -1) != n_shards)
      return fail(s.label + ": its manifest says " +
                  (sh.is_object() ? "shard " + sh.value("index", nlohmann::json()).dump() + " of " +
                                        sh.value("count", nlohmann::json()).dump()
                                  : std::string("it is not a shard")) +
                  " (a duplicated or misplaced shard folder?)");
    const std::string sha = s.manifest.value("spec_sha256", "");
    if (sha256_hex(s.resolved) != sha)
      return fail(s.label + ": resolved_spec.yaml does not match the manifest's spec_sha256");
    shards.push_back(std::move(s));
  }
  const ShardFiles& first = shards.front();
  for (const ShardFiles& s : shards) {
    if (s.manifest.value("spec_sha256", "") != first.manifest.value("spec_sha256", ""))
      return fail(s.label + " is from a different spec than " + first.label + " (spec_sha256 " +
                  s.manifest.value("spec_sha256", "").substr(0, 12) + "... vs " +
                  first.manifest.value("spec_sha256", "").substr(0, 12) +
                  "...): a foreign shard; rerun it with the same spec");
    if (s.manifest.value("version", "") != first.manifest.value("version", ""))
      return fail(s.label + " was written by vsrun " + s.manifest.value("version", "?") + ", " +
                  first.label + " by " + first.manifest.value("version", "?"));
    if (s.manifest.value("gains", nlohmann::json()) != first.manifest.value("gains", nlohmann::json()))
      return fail(s.label + " tuned other gains than " + first.label);
  }

  // The grid, from the resolved spec (it reads back to the same spec, spec/spec_yaml.h).
  spec::ParseResult parsed = spec::parse_spec_string(first.resolved, first.label + "/resolved_spec.yaml");
  if (!parsed.spec) {
    std::string msg = first.label + "/resolved_spec.yaml does not parse";
    if (!parsed.errors.empty()) msg += ": " + parsed.errors.front().str();
    return fail(msg);
  }
  if (spec::to_yaml_string(*parsed.spec) != first.resolved)
    return fail(first.label + "/resolved_spec.yaml was written by another vsrun version "
                              "(it does not resolve to itself)");
  const SweepPlan plan = make_plan(*parsed.spec);
  const std::int64_t n_all = static_cast<std::int64_t>(plan.episodes.size());

  std::vector<EpisodeResult> results(n_all);
  std::vector<char> have(n_all, 0);
  std::int64_t iterations = 0, resumed = 0;
  int threads = 1;
  double wall_s = 0, tuning_s = 0, episodes_per_s = 0, thread_seconds = 0;
  for (const ShardFiles& s : shards) {
    const nlohmann::json& m = s.manifest;
    const std::int64_t grid = m["shard"].value("grid_episodes", std::int64_t{-1});
    if (grid != n_all)
      return fail(s.label + ": grid of " + std::to_string(grid) + " episodes, the spec's has " +
                  std::to_string(n_all));
    std::int64_t owned = 0;
    for (std::int64_t i = 0; i < n_all; ++i) owned += s.shard.owns(i);
    if (m.value("episodes", std::int64_t{-1}) != owned)
      return fail(s.label + ": manifest counts " + m.value("episodes", nlohmann::json()).dump() +
                  " episodes, its slice has " + std::to_string(owned));
    const std::size_t eol = s.episodes.find('\n');
    if (s.episodes.compare(0, eol, episodes_header()) != 0)
      return fail(s.label + "/episodes.csv: header differs from this vsrun's columns");
    std::vector<EpisodeRow> rows;
    std::string err;
    if (!read_episodes_csv(s.episodes, s.label + "/episodes.csv", plan.episodes, &rows, &err))
      return fail(err);
    for (const EpisodeRow& r : rows) {
      if (!s.shard.owns(r.id))
        return fail(s.label + "/episodes.csv holds episode " + std::to_string(r.id) +
                    ", which belongs to shard " + std::to_string(r.id % n_shards + 1) + " of " +
                    std::to_string(n_shards));
      if (have[r.id]) return fail("episode " + std::to_string(r.id) + " is in two shards");
      have[r.id] = 1;
      results[r.id] = r.result;
    }
    if (static_cast<std::int64_t>(rows.size()) != owned)
      return fail(s.label + "/episodes.csv has " + std::to_string(rows.size()) + " of its " +
                  std::to_string(owned) + " episodes");

    // Trajectories: exactly the recorded episodes of this slice.
    std::set<std::string> expected, found;
    for (std::int64_t i = 0; i < n_all; ++i)
      if (s.shard.owns(i) && plan.episodes[i].record)
        expected.insert(trajectory_filename(plan.episodes[i]));
    const fs::path tdir = s.dir / "trajectories";
    if (fs::is_directory(tdir, ec))
      for (const auto& e : fs::directory_iterator(tdir, ec)) found.insert(e.path().filename().string());
    std::vector<std::string> lacking, extra;
    std::set_difference(expected.begin(), expected.end(), found.begin(), found.end(),
                        std::back_inserter(lacking));
    std::set_difference(found.begin(), found.end(), expected.begin(), expected.end(),
                        std::back_inserter(extra));
    if (!lacking.empty()) return fail(s.label + ": missing trajectories " + join(lacking));
    if (!extra.empty()) return fail(s.label + ": trajectories the spec does not record: " + join(extra));
    for (const std::string& f : expected)
      out->copies.emplace_back("trajectories/" + f, (tdir / f).string());

    iterations += m.value("iterations", std::int64_t{0});
    resumed += m.value("resumed_episodes", std::int64_t{0});
    const int t = m.value("threads", 1);
    threads = std::max(threads, t);
    const nlohmann::json& tm = m.value("timings", nlohmann::json::object());
    wall_s = std::max(wall_s, m.value("wall_s", 0.0));
    tuning_s = std::max(tuning_s, tm.value("gain_tuning_s", 0.0));
    episodes_per_s += tm.value("episodes_per_s", 0.0);
    thread_seconds += m.value("wall_s", 0.0) * t;
  }
  std::sort(out->copies.begin(), out->copies.end());

  std::ostringstream eps, sum;
  write_episodes_csv(eps, plan.episodes, results, nullptr);
  write_summary_csv(sum, plan.episodes, results, nullptr);

  // The manifest an unsharded run writes (cli/vsrun/run.cpp): the shards' common fields, counts
  // summed. Wall times of shards that ran side by side: wall_s is the longest shard, the rates
  // add up, and us_per_iteration_per_thread is over all the shards' thread-seconds.
  nlohmann::json m = first.manifest;
  m.erase("shard");
  m["episodes"] = n_all;
  m["iterations"] = iterations;
  m["resumed_episodes"] = resumed;
  m["threads"] = threads;
  m["wall_s"] = wall_s;
  m["timings"] = {{"gain_tuning_s", tuning_s},
                  {"sweep_s", wall_s},
                  {"episodes_per_s", episodes_per_s},
                  {"us_per_iteration_per_thread",
                   iterations > 0 ? 1e6 * thread_seconds / iterations : 0.0}};

  out->spec = *parsed.spec;
  out->results = std::move(results);
  out->name = m.value("name", "");
  out->spec_sha256 = m.value("spec_sha256", "");
  out->shards = n_shards;
  out->episodes = n_all;
  out->contents = {{"episodes.csv", eps.str()},
                   {"summary.csv", sum.str()},
                   {"resolved_spec.yaml", first.resolved},
                   {"manifest.json", m.dump(2) + "\n"}};
  return true;
}

}  // namespace

bool merge_shards(const std::string& results_folder, MergedFiles* out, std::string* error) {
  *out = MergedFiles();
  try {
    if (merge_shards_impl(results_folder, out, error)) return true;
  } catch (const nlohmann::json::exception& e) {
    // A field of a shard's manifest.json with the wrong type (hand-edited or foreign file).
    *error = "merge " + results_folder + ": a shard's manifest.json is malformed: " + e.what();
  }
  *out = MergedFiles();
  return false;
}

namespace {

// Hard-links (or, across file systems, copies) src to dst.
bool link_or_copy(const fs::path& src, const fs::path& dst, std::string* error) {
  std::error_code ec;
  fs::create_hard_link(src, dst, ec);
  if (!ec) return true;
  ec.clear();
  fs::copy_file(src, dst, ec);
  if (ec) {
    *error = "cannot copy " + src.string() + " to " + dst.string() + ": " + ec.message();
    return false;
  }
  return true;
}

bool link_tree(const fs::path& src, const fs::path& dst, std::string* error) {
  std::error_code ec;
  fs::create_directories(dst, ec);
  if (ec) {
    *error = "cannot create " + dst.string() + ": " + ec.message();
    return false;
  }
  for (auto it = fs::recursive_directory_iterator(src, ec); !ec && it != fs::end(it); it.increment(ec)) {
    const fs::path to = dst / fs::relative(it->path(), src);
    if (it->is_directory()) {
      fs::create_directories(to, ec);
      if (ec) break;
    } else if (!link_or_copy(it->path(), to, error)) {
      return false;
    }
  }
  if (ec) {
    *error = "cannot link " + src.string() + " into the staging folder: " + ec.message();
    return false;
  }
  return true;
}

}  // namespace

// Why `dest` cannot take the merged results without --force: files merge did not write.
// Merged results (manifest.json), and vsplot's figures/ drawn from them, are merge's own.
static std::string foreign_files(const fs::path& dest) {
  std::error_code ec;
  const bool merged = fs::exists(dest / "manifest.json", ec);
  std::vector<std::string> foreign;
  for (const auto& e : fs::directory_iterator(dest, ec)) {
    const std::string f = e.path().filename().string();
    if (f == "shards") continue;
    if (merged && (f == "manifest.json" || f == "episodes.csv" || f == "summary.csv" ||
                   f == "resolved_spec.yaml" || f == "expectations.csv" || f == "trajectories" ||
                   f == "figures"))
      continue;
    foreign.push_back(f);
  }
  std::sort(foreign.begin(), foreign.end());
  return join(foreign);
}

bool write_merged(const std::string& results_folder, const MergedFiles& files, bool force,
                  std::string* error) {
  fs::path dest = fs::path(results_folder).lexically_normal();
  if (dest.filename().empty()) dest = dest.parent_path();
  // The folder is results/<name>: its last part is the spec's name, one safe path component,
  // never `.` or `..` (which would make the staging folder and the exchange act on the
  // results root or its parent).
  const std::string base = dest.filename().string();
  if (base.empty() || base == "." || base == ".." || base != files.name) {
    *error = results_folder + " is not the results folder of '" + files.name +
             "' (expected a path ending in /" + files.name + ")";
    return false;
  }
  const std::string problem = destination_problem(dest.string());
  if (!problem.empty()) {
    *error = problem;
    return false;
  }
  std::error_code ec;
  if (fs::exists(dest / "manifest.json", ec) && !force) {
    *error = dest.string() + " already holds merged results (use --force to replace them)";
    return false;
  }
  const std::string foreign = foreign_files(dest);
  if (!foreign.empty() && !force) {
    *error = dest.string() + " holds files merge did not write (" + foreign +
             "); move them, or use --force to replace them";
    return false;
  }
  const fs::path parent = dest.has_parent_path() ? dest.parent_path() : fs::path(".");
  const std::string prefix = "." + base + ".merge-";

  // Staging folders of merges that were killed are removed here.
  remove_stale_staging(parent.string(), prefix, dest.string());
  const fs::path staging = parent / (prefix + std::to_string(::getpid()));
  if (::mkdir(staging.c_str(), 0755) != 0) {
    *error = "cannot create " + staging.string() + ": " + std::strerror(errno);
    return false;
  }
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code e;
      if (!p.empty()) fs::remove_all(p, e);
    }
  } cleanup{staging};

  for (const auto& [rel, content] : files.contents) {
    const fs::path p = staging / rel;
    fs::create_directories(p.parent_path(), ec);
    if (!write_new_file(p.string(), content, error)) return false;
  }
  for (const auto& [rel, src] : files.copies) {
    const fs::path p = staging / rel;
    fs::create_directories(p.parent_path(), ec);
    if (!link_or_copy(src, p, error)) return false;
  }
  if (!link_tree(dest / "shards", staging / "shards", error)) return false;

  if (!commit_folder(staging.string(), dest.string(), true, error)) return false;
  cleanup.p.clear();  // commit_folder removed the old folder
  return true;
}

}  // namespace vs
