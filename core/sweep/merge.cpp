#include "sweep/merge.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "results/episodes_reader.h"
#include "results/file_io.h"
#include "results/results_dir.h"
#include "results/tables.h"
#include "spec/spec_yaml.h"
#include "sweep/shard.h"
#include "sweep/sweep.h"

namespace fs = std::filesystem;

namespace vs {

namespace {

// The interrupt flag of the merge under way (SIGINT, SIGTERM), looked at between files and
// every few thousand rows; set by merge_shards for the one merge a process runs at a time.
thread_local const std::atomic<bool>* t_stop = nullptr;
bool stopped() { return t_stop && t_stop->load(); }

// Shard files are read as regular files only, never through a link, within the size limits
// (results/file_io.h); "" or why not.
std::string read_file(const fs::path& p, std::string* out,
                      std::uint64_t max_bytes = kMaxResultsTableBytes) {
  std::string why;
  return read_regular_file(p.string(), out, &why, max_bytes, t_stop) ? "" : why;
}

std::string join(const std::vector<std::string>& v, std::size_t max_items = 8) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < max_items; ++i) s += (i ? ", " : "") + v[i];
  if (v.size() > max_items) s += ", ... (" + std::to_string(v.size()) + " in all)";
  return s;
}

// A message for merge to report; the functions below return "" when all is well.
using Problem = std::string;

struct ShardFiles {
  Shard shard;
  std::string label;  // "shards/K-of-N"
  fs::path dir;
  Manifest manifest;
  std::string resolved;
  std::string episodes;
};

// Which shard folders results/<name>/shards/ holds: all K of one N, or why not. Hidden entries
// are the staging folders of shards still running (results/results_dir.h), not shards yet.
Problem find_shard_count(const fs::path& shards_dir, int* n_shards) {
  std::error_code ec;
  if (!fs::is_directory(shards_dir, ec))
    return "no shards/ folder (run `vsrun SPEC --shard K/N` for every K first)";
  static const std::regex kShardName("([0-9]+)-of-([0-9]+)");
  std::map<int, std::set<int>> by_count;  // N -> {K}
  for (const auto& entry : fs::directory_iterator(shards_dir, ec)) {
    const std::string f = entry.path().filename().string();
    if (f.empty() || f[0] == '.') continue;
    std::smatch m;
    if (!entry.is_directory() || !std::regex_match(f, m, kShardName))
      return "shards/" + f + " is not a shard folder (expected K-of-N)";
    if (m[1].length() > 7 || m[2].length() > 7) return "shards/" + f + ": not a valid shard";
    const long k = std::stol(m[1]), n = std::stol(m[2]);
    if (k < 1 || n < 1 || k > n || n > 1000000)
      return "shards/" + f + ": not a valid shard (need 1 <= K <= N)";
    by_count[static_cast<int>(n)].insert(static_cast<int>(k));
  }
  if (ec) return "cannot list shards/: " + ec.message();
  if (by_count.empty()) return "shards/ holds no finished shard";
  if (by_count.size() > 1) {
    std::vector<std::string> counts;
    for (const auto& [n, ks] : by_count)
      counts.push_back("N=" + std::to_string(n) + " (" + std::to_string(ks.size()) + " shards)");
    return "shards of more than one sharding: " + join(counts) +
           "; remove the folders of the one you do not want";
  }
  *n_shards = by_count.begin()->first;
  const std::set<int>& present = by_count.begin()->second;
  std::vector<std::string> missing;
  for (int k = 1; k <= *n_shards; ++k)
    if (!present.count(k)) missing.push_back(std::to_string(k) + "-of-" + std::to_string(*n_shards));
  if (!missing.empty())
    return "missing " + std::to_string(missing.size()) + " of " + std::to_string(*n_shards) +
           " shards: " + join(missing) + " (still running, failed, or not started?)";
  return "";
}

// The files of a shard folder other than manifest.json, by relative path.
std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it); it.increment(ec)) {
    if (it->is_directory(ec)) continue;
    const std::string rel = fs::relative(it->path(), dir, ec).generic_string();
    if (rel != "manifest.json") found.insert(rel);
  }
  return found;
}

// Every file the shard's manifest lists is there with the sha256 it was written with, and the
// shard folder holds no file the shard did not write: an edited outcome, iteration count or
// trajectory, or a file from another run, is found here.
Problem check_shard_files(const ShardFiles& s) {
  const std::set<std::string> found = files_in(s.dir);
  std::vector<std::string> missing, unlisted;
  for (const auto& [rel, sha] : s.manifest.files) {
    if (!found.count(rel)) {
      missing.push_back(rel);
      continue;
    }
    std::string actual, why;
    if (!sha256_of_regular_file((s.dir / rel).string(), &actual, &why, kMaxResultsTableBytes, t_stop))
      return s.label + ": " + why;
    if (actual != sha)
      return s.label + "/" + rel + " is not the file that shard wrote (its sha256 " +
             actual.substr(0, 12) + "... differs from the manifest's " + sha.substr(0, 12) +
             "...): edited or replaced; rerun the shard";
  }
  for (const std::string& rel : found)
    if (!s.manifest.files.count(rel)) unlisted.push_back(rel);
  if (!missing.empty())
    return s.label + ": missing " + join(missing) + " (listed in its manifest.json)";
  if (!unlisted.empty())
    return s.label + ": files its manifest.json does not list: " + join(unlisted) +
           " (not written by that shard; remove them)";
  return "";
}

// Reads shards/K-of-N/ and checks it on its own: a readable manifest naming this K and N, a
// resolved spec matching its hash, and every file as the shard wrote it.
Problem read_shard(const fs::path& shards_dir, int k, int n_shards, ShardFiles* s) {
  s->shard.index = k;
  s->shard.count = n_shards;
  s->label = "shards/" + s->shard.folder();
  s->dir = shards_dir / s->shard.folder();
  std::string text, why;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(s->dir / "manifest.json", ec)))
    return s->label + ": no manifest.json (not a finished shard)";
  if (const std::string e = read_file(s->dir / "manifest.json", &text, kMaxResultsMetadataBytes);
      !e.empty())
    return s->label + ": " + e;
  if (!read_manifest(text, s->label + "/manifest.json", &s->manifest, &why)) return why;
  const std::optional<Manifest::Shard>& sh = s->manifest.shard;
  if (!sh || sh->index != k || sh->count != n_shards)
    return s->label + ": its manifest says " +
           (sh ? "shard " + std::to_string(sh->index) + " of " + std::to_string(sh->count)
               : std::string("it is not a shard")) +
           " (a duplicated or misplaced shard folder?)";
  if (const std::string e = read_file(s->dir / "resolved_spec.yaml", &s->resolved,
                                      kMaxResultsMetadataBytes);
      !e.empty())
    return s->label + ": " + e;
  if (spec_hash(s->resolved, s->manifest.law_code) != s->manifest.spec_sha256)
    return s->label + ": resolved_spec.yaml does not match the manifest's spec_sha256";
  if (const Problem p = check_shard_files(*s); !p.empty()) return p;
  if (const std::string e = read_file(s->dir / "episodes.csv", &s->episodes); !e.empty())
    return s->label + ": " + e;
  return "";
}

// The shards are of one spec (the same hash: resolved spec and law code), one vsrun, one set of
// tuned gains.
Problem check_same_sweep(const std::vector<ShardFiles>& shards) {
  const ShardFiles& first = shards.front();
  const Manifest& f = first.manifest;
  for (const ShardFiles& s : shards) {
    const Manifest& m = s.manifest;
    if (m.spec_sha256 != f.spec_sha256)
      return s.label + " is from a different spec than " + first.label + " (spec_sha256 " +
             m.spec_sha256.substr(0, 12) + "... vs " + f.spec_sha256.substr(0, 12) +
             "...): a foreign shard; rerun it with the same spec" +
             (m.law_code.empty() && f.law_code.empty() ? "" : " and the same law code");
    if (m.version != f.version)
      return s.label + " was written by vsrun " + m.version + ", " + first.label + " by " + f.version;
    if (m.gains != f.gains) return s.label + " tuned other gains than " + first.label;
  }
  return "";
}

// The spec the shards ran, read back from the first shard's resolved_spec.yaml (it reads back to
// the same spec, spec/spec_yaml.h).
Problem read_spec(const ShardFiles& first, spec::Spec* out) {
  spec::ParseResult parsed = spec::parse_spec_string(first.resolved, first.label + "/resolved_spec.yaml");
  if (!parsed.spec) {
    std::string msg = first.label + "/resolved_spec.yaml does not parse";
    if (!parsed.errors.empty()) msg += ": " + parsed.errors.front().str();
    return msg;
  }
  if (spec::to_yaml_string(*parsed.spec) != first.resolved)
    return first.label + "/resolved_spec.yaml was written by another vsrun version "
                         "(it does not resolve to itself)";
  if (!parsed.spec->is_servo())
    return first.label + "/resolved_spec.yaml is a homography study, which runs whole: no "
                         "shards of it to merge";
  *out = *parsed.spec;
  return "";
}

// One shard's episodes.csv into `results`: exactly the episodes of its slice, none twice.
Problem collect_episodes(const ShardFiles& s, const SweepPlan& plan,
                         std::vector<EpisodeResult>* results, std::vector<char>* have) {
  const std::int64_t n_all = static_cast<std::int64_t>(plan.episodes.size());
  const int n_shards = s.shard.count;
  if (!s.manifest.shard || s.manifest.shard->grid_episodes != n_all)
    return s.label + ": grid of " +
           std::to_string(s.manifest.shard ? s.manifest.shard->grid_episodes : -1) +
           " episodes, the spec's has " + std::to_string(n_all);
  std::int64_t owned = 0;
  for (std::int64_t i = 0; i < n_all; ++i) owned += s.shard.owns(i);
  if (s.manifest.episodes != owned)
    return s.label + ": manifest counts " + std::to_string(s.manifest.episodes) +
           " episodes, its slice has " + std::to_string(owned);
  const std::size_t eol = s.episodes.find('\n');
  if (s.episodes.compare(0, eol, episodes_header()) != 0)
    return s.label + "/episodes.csv: header differs from this vsrun's columns";
  std::vector<EpisodeRow> rows;
  std::string err;
  if (!read_episodes_csv(s.episodes, s.label + "/episodes.csv", plan.episodes, &rows, &err, t_stop))
    return err;
  for (const EpisodeRow& r : rows) {
    if (!s.shard.owns(r.id))
      return s.label + "/episodes.csv holds episode " + std::to_string(r.id) +
             ", which belongs to shard " + std::to_string(r.id % n_shards + 1) + " of " +
             std::to_string(n_shards);
    if ((*have)[r.id]) return "episode " + std::to_string(r.id) + " is in two shards";
    (*have)[r.id] = 1;
    (*results)[r.id] = r.result;
  }
  if (static_cast<std::int64_t>(rows.size()) != owned)
    return s.label + "/episodes.csv has " + std::to_string(rows.size()) + " of its " +
           std::to_string(owned) + " episodes";
  return "";
}

// One shard's trajectories: exactly the recorded episodes of its slice, each to be copied.
Problem collect_trajectories(const ShardFiles& s, const SweepPlan& plan,
                             std::vector<MergedFiles::Copy>* copies) {
  std::set<std::string> expected, found;
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(plan.episodes.size()); ++i)
    if (s.shard.owns(i) && plan.episodes[i].record)
      expected.insert(trajectory_filename(plan.episodes[i]));
  for (const auto& [rel, sha] : s.manifest.files)
    if (rel.rfind("trajectories/", 0) == 0) found.insert(rel.substr(13));
  std::vector<std::string> lacking, extra;
  std::set_difference(expected.begin(), expected.end(), found.begin(), found.end(),
                      std::back_inserter(lacking));
  std::set_difference(found.begin(), found.end(), expected.begin(), expected.end(),
                      std::back_inserter(extra));
  if (!lacking.empty()) return s.label + ": missing trajectories " + join(lacking);
  if (!extra.empty()) return s.label + ": trajectories the spec does not record: " + join(extra);
  for (const std::string& f : expected) {
    const std::string rel = "trajectories/" + f;
    copies->push_back({rel, (s.dir / rel).string(), s.manifest.files.at(rel)});
  }
  return "";
}

// The manifest an unsharded run writes (cli/vsrun/run.cpp): the shards' common fields, counts
// summed. Wall times of shards that ran side by side: wall_s is the longest shard, the rates add
// up, and us_per_iteration_per_thread is over all the shards' thread-seconds. `files` is filled
// in by write_merged.
Manifest merged_manifest(const std::vector<ShardFiles>& shards, std::int64_t n_all) {
  Manifest m = shards.front().manifest;
  m.shard.reset();
  m.files.clear();
  m.episodes = n_all;
  m.iterations = m.resumed_episodes = 0;
  m.threads = 1;
  m.wall_s = 0;
  double tuning_s = 0, episodes_per_s = 0, thread_seconds = 0;
  for (const ShardFiles& s : shards) {
    const Manifest& sm = s.manifest;
    m.iterations += sm.iterations;
    m.resumed_episodes += sm.resumed_episodes;
    m.threads = std::max(m.threads, sm.threads);
    m.wall_s = std::max(m.wall_s, sm.wall_s);
    tuning_s = std::max(tuning_s, sm.timings.gain_tuning_s);
    episodes_per_s += sm.timings.episodes_per_s;
    thread_seconds += sm.wall_s * sm.threads;
  }
  m.timings = {tuning_s, m.wall_s, episodes_per_s,
               m.iterations > 0 ? 1e6 * thread_seconds / m.iterations : 0.0};
  return m;
}

Problem merge(const fs::path& root, MergedFiles* out) {
  const fs::path shards_dir = root / "shards";
  int n_shards = 0;
  if (const Problem p = find_shard_count(shards_dir, &n_shards); !p.empty()) return p;

  std::vector<ShardFiles> shards(n_shards);
  for (int k = 1; k <= n_shards; ++k) {
    if (stopped()) return "interrupted";
    if (const Problem p = read_shard(shards_dir, k, n_shards, &shards[k - 1]); !p.empty()) return p;
  }
  if (const Problem p = check_same_sweep(shards); !p.empty()) return p;

  spec::Spec spec;
  if (const Problem p = read_spec(shards.front(), &spec); !p.empty()) return p;
  const SweepPlan plan = make_plan(spec);
  const std::int64_t n_all = static_cast<std::int64_t>(plan.episodes.size());

  std::vector<EpisodeResult> results(n_all);
  std::vector<char> have(n_all, 0);
  for (const ShardFiles& s : shards) {
    if (stopped()) return "interrupted";
    if (const Problem p = collect_episodes(s, plan, &results, &have); !p.empty()) return p;
    if (const Problem p = collect_trajectories(s, plan, &out->copies); !p.empty()) return p;
  }
  std::sort(out->copies.begin(), out->copies.end(),
            [](const MergedFiles::Copy& a, const MergedFiles::Copy& b) { return a.relpath < b.relpath; });

  std::ostringstream eps, sum;
  write_episodes_csv(eps, plan.episodes, results, nullptr);
  write_summary_csv(sum, plan.episodes, results, nullptr);
  out->manifest = merged_manifest(shards, n_all);
  out->spec = spec;
  out->results = std::move(results);
  out->name = out->manifest.name;
  out->spec_sha256 = out->manifest.spec_sha256;
  out->shards = n_shards;
  out->episodes = n_all;
  out->contents = {{"episodes.csv", eps.str()},
                   {"summary.csv", sum.str()},
                   {"resolved_spec.yaml", shards.front().resolved}};
  if (const std::string poses = initial_poses_csv(out->spec); !poses.empty())
    out->contents.emplace_back("poses.csv", poses);
  return "";
}

}  // namespace

bool merge_shards(const std::string& results_folder, MergedFiles* out, std::string* error,
                  const std::atomic<bool>* stop) {
  *out = MergedFiles();
  t_stop = stop;
  const Problem p = merge(fs::path(results_folder), out);
  t_stop = nullptr;
  if (p.empty()) return true;
  *error = "merge " + results_folder + ": " + p;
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

// Why `dest` cannot take the merged results without --force: files merge did not write.
// Merged results (manifest.json), and vsplot's figures/ drawn from them, are merge's own.
std::string foreign_files(const fs::path& dest) {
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

// Whether `dest` may take the merged results of spec `name`: it is results/<name> (its last
// part is the spec's name, one safe path component, never `.` or `..`, which would make the
// staging folder and the exchange act on the results root or its parent), a place results may
// be written, and without --force holds neither merged results nor files merge did not write.
Problem merge_destination_problem(const fs::path& dest, const std::string& name,
                               const std::string& results_folder, bool force) {
  const std::string base = dest.filename().string();
  if (base.empty() || base == "." || base == ".." || base != name)
    return results_folder + " is not the results folder of '" + name +
           "' (expected a path ending in /" + name + ")";
  if (const std::string problem = destination_problem(dest.string()); !problem.empty())
    return problem;
  if (force) return "";
  std::error_code ec;
  if (fs::exists(dest / "manifest.json", ec))
    return dest.string() + " already holds merged results (use --force to replace them)";
  if (const std::string foreign = foreign_files(dest); !foreign.empty())
    return dest.string() + " holds files merge did not write (" + foreign +
           "); move them, or use --force to replace them";
  return "";
}

// Writes the merged files into `staging`: the contents, the trajectories linked from their
// shards, manifest.json listing them all, and shards/ linked from `dest`.
bool stage_merged(const fs::path& staging, const fs::path& dest, const MergedFiles& files,
                  std::string* error) {
  std::error_code ec;
  Manifest manifest = files.manifest;
  for (const auto& [rel, content] : files.contents) {
    const fs::path p = staging / rel;
    fs::create_directories(p.parent_path(), ec);
    if (!write_new_file(p.string(), content, error)) return false;
    manifest.files[rel] = sha256_hex(content);
  }
  for (const MergedFiles::Copy& c : files.copies) {
    const fs::path p = staging / c.relpath;
    fs::create_directories(p.parent_path(), ec);
    if (!link_or_copy(c.source, p, error)) return false;
    manifest.files[c.relpath] = c.sha256;  // checked against the file by merge_shards
  }
  if (!write_new_file((staging / "manifest.json").string(), manifest_json(manifest), error))
    return false;
  return link_tree(dest / "shards", staging / "shards", error);
}

}  // namespace

bool write_merged(const std::string& results_folder, const MergedFiles& files, bool force,
                  std::string* error) {
  fs::path dest = fs::path(results_folder).lexically_normal();
  if (dest.filename().empty()) dest = dest.parent_path();
  if (const Problem p = merge_destination_problem(dest, files.name, results_folder, force);
      !p.empty()) {
    *error = p;
    return false;
  }
  const fs::path parent = dest.has_parent_path() ? dest.parent_path() : fs::path(".");
  const std::string prefix = "." + dest.filename().string() + ".merge-";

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
  if (!stage_merged(staging, dest, files, error)) return false;
  if (!commit_folder(staging.string(), dest.string(), true, error)) return false;
  cleanup.p.clear();  // commit_folder removed the old folder
  return true;
}

}  // namespace vs
