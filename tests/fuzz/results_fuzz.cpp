// libFuzzer targets over the readers of results files, each built from this file with
// VS_FUZZ_READER set to one of:
//   1 episodes.csv (results/episodes_reader.h) against a fixed small grid;
//   2 the sweep journal (results/journal.h, Journal::load), from a file;
//   3 merge's shard reader (sweep/merge.h, merge_shards), on a shard folder written from the
//     input: sections "=== <relative path>\n<bytes>" (manifest.json, episodes.csv,
//     resolved_spec.yaml, trajectories/...);
//   4 vsrun report's reader of a results folder (cli/vsrun/folder_readers.h,
//     parse_report_folder): manifest.json, then "\n=== expectations.csv\n", then that file;
//   5 vsrun compare's reader (parse_compare_table) of an episodes.csv, then the comparison of
//     its first controller with its last.
// The contract: the reader never crashes, throws or hangs, and what it accepts is consistent
// (episode ids in the grid and unique; a merge holds one result per grid episode). Any
// violation aborts, so libFuzzer keeps the input.
//
// Seeds are real results of the fixed spec below, written by the real writers: run the target
// once with VS_FUZZ_WRITE_SEEDS=<folder> (tests/fuzz/run_fuzz.sh does).
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "expect_io.h"
#include "folder_readers.h"
#include "results/episodes_reader.h"
#include "results/journal.h"
#include "results/manifest.h"
#include "results/results_dir.h"
#include "results/tables.h"
#include "spec/spec_yaml.h"
#include "sweep/merge.h"
#include "sweep/shard.h"
#include "sweep/sweep.h"

#ifndef VS_FUZZ_READER
#error "VS_FUZZ_READER must be 1 (episodes), 2 (journal), 3 (shard), 4 (report) or 5 (compare)"
#endif

namespace fs = std::filesystem;

namespace {

const char* const kSpec =
    "name: fz\n"
    "task: {kind: optical_axis_rotation, magnitudes: [30, 90]}\n"
    "controllers: [ibvs]\n"
    "depth: [true, goal]\n"
    "noise: {sigma_px: [0, 0.5], trials: 2}\n"
    "gains: {ibvs: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}\n"
    "halt: {max_iterations: 20}\n"
    "record: [{magnitude: 90, depth: true, sigma_px: 0}]\n"
    "telemetry: {enabled: false}\n";

// Between manifest.json and expectations.csv in a report reader's input.
const char* const kReportSeparator = "\n=== expectations.csv\n";

struct Fixture {
  vs::spec::Spec spec;
  vs::SweepPlan plan;
  std::string resolved, sha;
  fs::path scratch;  // this process's own folder for the files a reader reads
};

Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    vs::spec::ParseResult r = vs::spec::parse_spec_string(kSpec, "fuzz.yaml");
    if (!r.spec) std::abort();
    x.spec = *r.spec;
    x.plan = vs::make_plan(x.spec);
    x.resolved = vs::spec::to_yaml_string(x.spec);
    x.sha = vs::sha256_hex(x.resolved);
    x.scratch = fs::temp_directory_path() / ("vs_results_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(x.scratch);
    return x;
  }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(fixture().scratch, ec);
    }
  } cleanup;
  return f;
}

void violated(const std::string& what) {
  std::fprintf(stderr, "results_fuzz: contract violated: %s\n", what.c_str());
  std::abort();
}

void spit(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << s;
}

// Seeds: a real sweep of the fixed spec written by the real writers.
void write_seeds(const fs::path& dir) {
  Fixture& f = fixture();
  vs::SweepRunOptions ro;
  ro.threads = 1;
  const vs::SweepOutput out = vs::run_sweep(f.plan, ro);
  const std::int64_t n = static_cast<std::int64_t>(f.plan.episodes.size());
  fs::create_directories(dir);
  std::ostringstream eps;
  vs::write_episodes_csv(eps, f.plan.episodes, out.results, nullptr);
  if (VS_FUZZ_READER == 1 || VS_FUZZ_READER == 5) spit(dir / "episodes.csv", eps.str());
  if (VS_FUZZ_READER == 4) {
    vs::Manifest m;
    m.name = f.spec.name;
    m.version = VS_VERSION;
    m.spec = vs::spec::to_json(f.spec);
    m.spec["paper"] = "4.1";
    m.spec_sha256 = f.sha;
    m.target_points_m = vs::manifest_target_points(vs::spec::target_of(f.spec.target));
    m.gains = {{"ibvs", {{"source", "explicit"}}}};
    m.episodes = n;
    spit(dir / "report_folder",
         vs::manifest_json(m) + kReportSeparator +
             "id,paper,claim,status,verdict,measured,selected,reason\n"
             "a,4.1.1,,expected,pass,success 1 of 1,1,\n"
             "b,4.1.2,\"a claim, quoted\",known_difference,known_difference,converged,8,\"why\nnot\"\n"
             "c,,c,expected,empty_selection,,0,\n");
  }
  if (VS_FUZZ_READER == 2) {
    std::string err;
    const fs::path p = dir / "journal";
    auto j = vs::Journal::create(p.string(), f.sha, n, &err);
    if (!j) violated("cannot write the journal seed: " + err);
    for (std::int64_t i = 0; i < n; ++i)
      if (!f.plan.episodes[i].record) j->append(i, out.results[i]);
    j->sync();
  }
  if (VS_FUZZ_READER == 3) {
    for (int count : {1, 2}) {
      std::string all;
      for (int k = 1; k <= count; ++k) {
        const vs::Shard sh{k, count};
        auto owned = [&](std::int64_t i) { return sh.owns(i); };
        std::ostringstream e;
        vs::write_episodes_csv(e, f.plan.episodes, out.results, owned);
        vs::Manifest m;
        m.name = f.spec.name;
        m.version = VS_VERSION;
        m.spec = vs::spec::to_json(f.spec);
        m.spec_sha256 = f.sha;
        m.target_points_m = vs::manifest_target_points(vs::spec::target_of(f.spec.target));
        m.gains = {{"ibvs", {{"source", "explicit"}}}};
        m.shard = vs::Manifest::Shard{k, count, n};
        std::map<std::string, std::string> files = {{"episodes.csv", e.str()},
                                                    {"resolved_spec.yaml", f.resolved}};
        for (const auto& [id, traj] : out.trajectories)
          if (owned(id)) {
            std::ostringstream t;
            vs::write_trajectory_csv(t, traj);
            files["trajectories/" + vs::trajectory_filename(f.plan.episodes[id])] = t.str();
          }
        for (std::int64_t i = 0; i < n; ++i) m.episodes += owned(i);
        for (const auto& [rel, bytes] : files) m.files[rel] = vs::sha256_hex(bytes);
        files["manifest.json"] = vs::manifest_json(m);
        for (const auto& [rel, bytes] : files) all += "=== " + sh.folder() + "/" + rel + "\n" + bytes;
      }
      spit(dir / ("shards_of_" + std::to_string(count)), all);
    }
  }
}

void check_episodes(const std::string& text) {
  const Fixture& f = fixture();
  std::vector<vs::EpisodeRow> rows;
  std::string err;
  if (!vs::read_episodes_csv(text, "fuzz.csv", f.plan.episodes, &rows, &err)) {
    if (err.empty()) violated("refused without a message");
    return;
  }
  std::set<std::int64_t> seen;
  for (const vs::EpisodeRow& r : rows) {
    if (r.id < 0 || r.id >= static_cast<std::int64_t>(f.plan.episodes.size())) violated("id outside the grid");
    if (!seen.insert(r.id).second) violated("an episode accepted twice");
  }
}

void check_journal(const std::string& text) {
  const Fixture& f = fixture();
  const fs::path p = f.scratch / "journal";
  spit(p, text);
  std::map<std::int64_t, vs::EpisodeResult> done;
  std::string err;
  const std::int64_t n = static_cast<std::int64_t>(f.plan.episodes.size());
  if (!vs::Journal::load(p.string(), f.sha, n, &done, &err)) {
    if (err.empty()) violated("refused without a message");
    return;
  }
  for (const auto& [id, r] : done)
    if (id < 0 || id >= n) violated("journaled id outside the grid");
}

// Only plain relative paths inside the folder: the reader is fuzzed, not the file system.
bool safe_relpath(const std::string& p) {
  if (p.empty() || p.size() > 200 || p[0] == '/') return false;
  for (char c : p)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' || c == '/'))
      return false;
  for (const auto& part : fs::path(p))
    if (part == ".." || part == ".") return false;
  return true;
}

void check_shards(const std::string& text) {
  const Fixture& f = fixture();
  const fs::path folder = f.scratch / "fz";
  std::error_code ec;
  fs::remove_all(folder, ec);
  fs::create_directories(folder / "shards");
  int files = 0;
  for (std::size_t pos = 0; pos < text.size() && files < 64;) {
    if (text.compare(pos, 4, "=== ") != 0) break;
    const std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) break;
    const std::string rel = text.substr(pos + 4, eol - pos - 4);
    std::size_t next = text.find("\n=== ", eol);
    next = next == std::string::npos ? text.size() : next + 1;
    if (safe_relpath(rel)) {
      spit(folder / "shards" / rel, text.substr(eol + 1, next - eol - 1));
      ++files;
    }
    pos = next;
  }
  vs::MergedFiles m;
  std::string err;
  if (!vs::merge_shards(folder.string(), &m, &err)) {
    if (err.empty()) violated("refused without a message");
    if (!m.contents.empty() || !m.copies.empty()) violated("a refused merge left files to write");
    return;
  }
  if (static_cast<std::int64_t>(m.results.size()) != m.episodes) violated("results != episodes");
  if (m.contents.empty()) violated("a merge with nothing to write");
}

void check_report(const std::string& text) {
  const std::size_t sep = text.find(kReportSeparator);
  if (sep == std::string::npos) return;
  vs::cli::ReportFolder f;
  std::string err;
  if (!vs::cli::parse_report_folder(text.substr(0, sep), "manifest.json",
                                    text.substr(sep + std::strlen(kReportSeparator)),
                                    "expectations.csv", &f, &err)) {
    if (err.empty()) violated("refused without a message");
    return;
  }
  // What vsrun report reads of a row: fields 0-6, and 7 when there.
  for (const auto& row : f.rows)
    if (row.size() < 7 || row.size() > 8) violated("a row of the wrong width accepted");
}

void check_compare(const std::string& text) {
  vs::EpisodeTable t;
  std::string err;
  if (!vs::cli::parse_compare_table(text, "episodes.csv", &t, &err)) {
    if (err.empty()) violated("refused without a message");
    return;
  }
  const std::vector<std::string> controllers = vs::table_controllers(t);
  if (controllers.empty()) return;
  vs::Comparison c;
  if (!vs::compare_controllers(t, controllers.front(), t, controllers.back(), &c, &err)) {
    if (err.empty()) violated("a comparison refused without a message");
    return;
  }
  for (const vs::CellComparison& cell : c.cells)
    if (cell.n <= 0 || !(cell.success_a >= 0 && cell.success_a <= 1)) violated("a cell out of range");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("VS_FUZZ_WRITE_SEEDS")) write_seeds(dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    if (VS_FUZZ_READER == 1) check_episodes(text);
    if (VS_FUZZ_READER == 2) check_journal(text);
    if (VS_FUZZ_READER == 3) check_shards(text);
    if (VS_FUZZ_READER == 4) check_report(text);
    if (VS_FUZZ_READER == 5) check_compare(text);
  } catch (const std::exception& e) {
    violated(std::string("uncaught exception: ") + e.what());
  }
  return 0;
}
