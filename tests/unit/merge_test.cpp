// Shards merged back (sweep/merge.h) and episodes.csv read back (results/episodes_reader.h).
// Ground truth: the files the writers of results/tables.h produce for the whole grid. The real
// vsrun binary is compared with itself (shards + merge vs unsharded) in
// tests/specs/cli/shard_merge.sh.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "results/episodes_reader.h"
#include "results/manifest.h"
#include "results/results_dir.h"
#include "results/tables.h"
#include "spec/spec_yaml.h"
#include "sweep/merge.h"
#include "sweep/shard.h"
#include "sweep/sweep.h"

namespace fs = std::filesystem;

namespace vs {
namespace {

const char* const kSpec = R"(
name: mergetest
seed: 7
task:
  kind: optical_axis_rotation
  magnitudes: [30, 90, 150]
controllers: [ibvs]
depth: [true, goal]
noise:
  sigma_px: [0.0, 0.5]
  trials: 2
gains:
  ibvs: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
record:
  - {controller: ibvs, magnitude: 90, depth: true, sigma_px: 0.0}
  - {controller: ibvs, magnitude: 150, depth: goal, sigma_px: 0.5, trial: [0, 1]}
)";

spec::Spec the_spec() {
  spec::ParseResult r = spec::parse_spec_string(kSpec, "merge_test.yaml");
  EXPECT_TRUE(r.errors.empty()) << (r.errors.empty() ? "" : r.errors[0].str());
  return *r.spec;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
void spit(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << s;
}

// The sweep run once, whole: the ground truth every merge is compared with.
struct Truth {
  spec::Spec spec;
  SweepPlan plan;
  SweepOutput out;
  std::string resolved, sha, episodes_csv, summary_csv;
};
const Truth& truth() {
  static const Truth t = [] {
    Truth t;
    t.spec = the_spec();
    t.plan = make_plan(t.spec);
    SweepRunOptions ro;
    ro.threads = 2;
    t.out = run_sweep(t.plan, ro);
    t.resolved = spec::to_yaml_string(t.spec);
    t.sha = sha256_hex(t.resolved);
    std::ostringstream e, s;
    write_episodes_csv(e, t.plan.episodes, t.out.results, nullptr);
    write_summary_csv(s, t.plan.episodes, t.out.results, nullptr);
    t.episodes_csv = e.str();
    t.summary_csv = s.str();
    return t;
  }();
  return t;
}

// Writes results/<name>/shards/K-of-N/ as `vsrun --shard K/N` does (cli/vsrun/run.cpp).
void write_shard(const fs::path& folder, const Shard& sh, const Truth& t,
                 const std::string& sha_override = "") {
  const fs::path d = folder / "shards" / sh.folder();
  auto owned = [&](std::int64_t i) { return sh.owns(i); };
  std::ostringstream eps;
  write_episodes_csv(eps, t.plan.episodes, t.out.results, owned);
  spit(d / "episodes.csv", eps.str());
  std::int64_t n = 0, iters = 0;
  for (std::int64_t i = 0; i < (std::int64_t)t.plan.episodes.size(); ++i)
    if (owned(i)) {
      ++n;
      iters += t.out.results[i].iterations + 1;
    }
  for (const auto& [id, traj] : t.out.trajectories) {
    if (!owned(id)) continue;
    std::ostringstream os;
    write_trajectory_csv(os, traj);
    spit(d / "trajectories" / trajectory_filename(t.plan.episodes[id]), os.str());
  }
  spit(d / "resolved_spec.yaml", t.resolved);
  Manifest m;
  m.name = t.spec.name;
  m.version = "test";
  m.spec = spec::to_json(t.spec);
  m.spec_sha256 = sha_override.empty() ? t.sha : sha_override;
  m.target_points_m = manifest_target_points(spec::target_of(t.spec.target));
  m.gains = {{"ibvs", {{"source", "explicit"}}}};
  m.threads = 1;
  m.episodes = n;
  m.iterations = iters;
  m.wall_s = 0.5;
  m.shard = Manifest::Shard{sh.index, sh.count, static_cast<std::int64_t>(t.plan.episodes.size())};
  m.timings = {0.0, 0.5, 2.0, 1.0};
  for (const auto& e : fs::recursive_directory_iterator(d))
    if (e.is_regular_file()) m.files[fs::relative(e.path(), d).generic_string()] = sha256_hex(slurp(e.path()));
  spit(d / "manifest.json", manifest_json(m));
}

// After a test edits a shard's file on purpose: the manifest lists the files as they are now,
// so that the checks behind the hashes are reached.
void rehash(const fs::path& d) {
  auto man = nlohmann::json::parse(slurp(d / "manifest.json"));
  man["files"] = nlohmann::json::object();
  for (const auto& e : fs::recursive_directory_iterator(d))
    if (e.is_regular_file() && e.path().filename() != "manifest.json")
      man["files"][fs::relative(e.path(), d).generic_string()] = sha256_hex(slurp(e.path()));
  spit(d / "manifest.json", man.dump(2) + "\n");
}

class MergeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("vs_merge_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    folder_ = root_ / "mergetest";
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(root_); }
  void write_all(int n) {
    for (int k = 1; k <= n; ++k) write_shard(folder_, Shard{k, n}, truth());
  }
  std::string merge_error() {
    MergedFiles m;
    std::string err;
    EXPECT_FALSE(merge_shards(folder_.string(), &m, &err));
    EXPECT_TRUE(m.contents.empty());
    return err;
  }
  const std::string* content(const MergedFiles& m, const std::string& rel) {
    for (const auto& [r, c] : m.contents)
      if (r == rel) return &c;
    return nullptr;
  }
  fs::path root_, folder_;
};

TEST(EpisodesReader, RoundTripsEveryRowByteForByte) {
  const Truth& t = truth();
  std::vector<EpisodeRow> rows;
  std::string err;
  ASSERT_TRUE(read_episodes_csv(t.episodes_csv, "e.csv", t.plan.episodes, &rows, &err)) << err;
  ASSERT_EQ(rows.size(), t.plan.episodes.size());
  std::vector<EpisodeResult> back(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].id, (std::int64_t)i);  // file order = grid order
    back[rows[i].id] = rows[i].result;
    const EpisodeResult& a = t.out.results[i];
    const EpisodeResult& b = rows[i].result;
    EXPECT_EQ(a.outcome, b.outcome);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.wall_us, b.wall_us);
    // Exact doubles, not approximately: shortest round-trip formatting.
    EXPECT_EQ(a.final_error_px, b.final_error_px);
    EXPECT_EQ(a.final_true_error_px, b.final_true_error_px);
    EXPECT_EQ(a.max_feature_radius_px, b.max_feature_radius_px);
    EXPECT_EQ(a.max_camera_distance_m, b.max_camera_distance_m);
    EXPECT_EQ(a.max_camera_rotation_deg, b.max_camera_rotation_deg);
  }
  std::ostringstream again;
  write_episodes_csv(again, t.plan.episodes, back, nullptr);
  EXPECT_EQ(again.str(), t.episodes_csv);
}

TEST(EpisodesReader, ExtremeNumbersRoundTrip) {
  const Truth& t = truth();
  std::vector<EpisodeResult> r(t.plan.episodes.size());
  const double vals[] = {std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::denorm_min(),
                         std::numeric_limits<double>::max(),
                         0.1 + 0.2,
                         -1e-300,
                         123456789.00000001};
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double v = vals[i % 8];
    r[i].final_error_px = v;
    r[i].final_true_error_px = -v;
    r[i].max_feature_radius_px = v * 3;
    r[i].outcome = static_cast<Outcome>(i % kNumOutcomes);
    r[i].iterations = static_cast<int>(i * 7);
    r[i].wall_us = static_cast<std::int64_t>(i) << 33;
  }
  std::ostringstream os;
  write_episodes_csv(os, t.plan.episodes, r, nullptr);
  std::vector<EpisodeRow> rows;
  std::string err;
  ASSERT_TRUE(read_episodes_csv(os.str(), "e.csv", t.plan.episodes, &rows, &err)) << err;
  for (const EpisodeRow& row : rows) {
    const EpisodeResult& a = r[row.id];
    const EpisodeResult& b = row.result;
    EXPECT_EQ(a.outcome, b.outcome);
    EXPECT_EQ(a.wall_us, b.wall_us);
    if (std::isnan(a.final_error_px)) {
      EXPECT_TRUE(std::isnan(b.final_error_px));
    } else {
      EXPECT_EQ(std::memcmp(&a.final_error_px, &b.final_error_px, sizeof(double)), 0);
      EXPECT_EQ(a.max_feature_radius_px, b.max_feature_radius_px);
    }
  }
}

TEST(EpisodesReader, RejectsBadRows) {
  const Truth& t = truth();
  const std::string& good = t.episodes_csv;
  const std::size_t h = good.find('\n') + 1;
  const std::size_t r1 = good.find('\n', h) + 1;
  const std::string header = good.substr(0, h), row0 = good.substr(h, r1 - h);
  auto err_of = [&](const std::string& text) {
    std::vector<EpisodeRow> rows;
    std::string err;
    EXPECT_FALSE(read_episodes_csv(text, "x.csv", t.plan.episodes, &rows, &err));
    return err;
  };
  auto replace_col = [&](std::string row, int col, const std::string& v) {
    std::size_t a = 0;
    for (int c = 0; c < col; ++c) a = row.find(',', a) + 1;
    const std::size_t b = row.find_first_of(",\n", a);
    return row.replace(a, b - a, v);
  };
  EXPECT_NE(err_of(header + row0 + row0).find("x.csv:3: episode 0 appears twice"), std::string::npos);
  EXPECT_NE(err_of(header + replace_col(row0, 2, "45")).find("not in the spec's grid"), std::string::npos);
  EXPECT_NE(err_of(header + replace_col(row0, 6, "12345")).find("seed differs"), std::string::npos);
  EXPECT_NE(err_of(header + replace_col(row0, 9, "0.5x")).find("bad final_error_px"), std::string::npos);
  EXPECT_NE(err_of(header + replace_col(row0, 7, "won")).find("bad outcome"), std::string::npos);
  EXPECT_NE(err_of(header + row0.substr(0, row0.size() - 1)).find("not terminated"), std::string::npos);
  // The identification columns and the outcome (8), then one column per metric.
  EXPECT_NE(err_of(header + "ibvs,1\n")
                .find("x.csv:2: expected " + std::to_string(8 + kNumMetrics) + " columns"),
            std::string::npos);
  EXPECT_NE(err_of("controller,task\n").find("no column 'magnitude'"), std::string::npos);
  EXPECT_NE(err_of("").find("empty"), std::string::npos);
}

// 0.3 as a spec writes it and as a {from, to, step} range computes it (0.1 * 3, written
// 0.30000000000000004) are one grid value (geometry/grid_value.h): a row of either finds the
// episode of the other, for the magnitude and for sigma_px.
TEST(EpisodesReader, AGridValueWrittenOrComputedIsOneEpisode) {
  auto plan_of = [](double v) {
    std::vector<Episode> plan(2);
    for (int i = 0; i < 2; ++i) {
      plan[i].id = i;
      plan[i].controller = "ibvs";
      plan[i].task = "optical_axis_translation";
      plan[i].magnitude = v;
      plan[i].sigma_px = i == 0 ? 0.0 : v;
      plan[i].seed = 7 + i;
    }
    return plan;
  };
  const double written = 0.3, computed = 0.1 * 3;
  ASSERT_NE(written, computed);
  for (const auto& [rows_of, plan] : {std::pair{written, computed}, std::pair{computed, written}}) {
    SCOPED_TRACE(rows_of == written ? "rows of 0.3 against 0.1 * 3" : "rows of 0.1 * 3 against 0.3");
    std::ostringstream csv;
    write_episodes_csv(csv, plan_of(rows_of), std::vector<EpisodeResult>(2), nullptr);
    std::vector<EpisodeRow> rows;
    std::string err;
    ASSERT_TRUE(read_episodes_csv(csv.str(), "e.csv", plan_of(plan), &rows, &err)) << err;
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].id, 0);
    EXPECT_EQ(rows[1].id, 1);
  }
  // Another value is no episode of the grid.
  std::ostringstream other;
  write_episodes_csv(other, plan_of(0.3 + 1e-6), std::vector<EpisodeResult>(2), nullptr);
  std::vector<EpisodeRow> rows;
  std::string err;
  EXPECT_FALSE(read_episodes_csv(other.str(), "e.csv", plan_of(written), &rows, &err));
  EXPECT_NE(err.find("not in the spec's grid"), std::string::npos) << err;
}

// Several N, including N larger than the grid (empty shards) and N = 1.
TEST_F(MergeTest, ShardsMergeToTheWholeRunsFiles) {
  const Truth& t = truth();
  const int grid = static_cast<int>(t.plan.episodes.size());
  for (int n : {1, 2, 3, 5, grid, grid + 7}) {
    SCOPED_TRACE("N=" + std::to_string(n));
    fs::remove_all(folder_ / "shards");
    write_all(n);
    MergedFiles m;
    std::string err;
    ASSERT_TRUE(merge_shards(folder_.string(), &m, &err)) << err;
    EXPECT_EQ(m.shards, n);
    EXPECT_EQ(m.episodes, grid);
    ASSERT_NE(content(m, "episodes.csv"), nullptr);
    EXPECT_EQ(*content(m, "episodes.csv"), t.episodes_csv);
    EXPECT_EQ(*content(m, "summary.csv"), t.summary_csv);
    EXPECT_EQ(*content(m, "resolved_spec.yaml"), t.resolved);
    const Manifest& man = m.manifest;
    EXPECT_FALSE(man.shard);
    EXPECT_EQ(man.episodes, grid);
    std::int64_t iters = 0;
    for (const auto& r : t.out.results) iters += r.iterations + 1;
    EXPECT_EQ(man.iterations, iters);
    EXPECT_EQ(man.spec_sha256, t.sha);
    EXPECT_DOUBLE_EQ(man.timings.episodes_per_s, 2.0 * n);  // rates add up
    // Every recorded episode's trajectory, from the shard that ran it.
    ASSERT_EQ(m.copies.size(), t.out.trajectories.size());
    for (const MergedFiles::Copy& c : m.copies) {
      EXPECT_EQ(c.relpath.rfind("trajectories/", 0), 0u);
      EXPECT_TRUE(fs::exists(c.source)) << c.source;
    }
  }
}

TEST_F(MergeTest, WritesAtomicallyAndKeepsTheShards) {
  write_all(3);
  MergedFiles m;
  std::string err;
  ASSERT_TRUE(merge_shards(folder_.string(), &m, &err)) << err;
  ASSERT_TRUE(write_merged(folder_.string(), m, false, &err)) << err;
  EXPECT_EQ(slurp(folder_ / "episodes.csv"), truth().episodes_csv);
  EXPECT_EQ(slurp(folder_ / "summary.csv"), truth().summary_csv);
  EXPECT_TRUE(fs::exists(folder_ / "manifest.json"));
  for (const auto& [id, traj] : truth().out.trajectories) {
    std::ostringstream os;
    write_trajectory_csv(os, traj);
    EXPECT_EQ(slurp(folder_ / "trajectories" / trajectory_filename(truth().plan.episodes[id])), os.str());
  }
  for (int k = 1; k <= 3; ++k)
    EXPECT_TRUE(fs::exists(folder_ / "shards" / (std::to_string(k) + "-of-3") / "episodes.csv"));
  // Nothing left beside it.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(root_)) entries += e.path() != folder_;
  EXPECT_EQ(entries, 0);

  // A second merge without --force refuses and changes nothing.
  const std::string before = slurp(folder_ / "manifest.json");
  spit(folder_ / "episodes.csv", "sentinel");
  ASSERT_TRUE(merge_shards(folder_.string(), &m, &err)) << err;
  EXPECT_FALSE(write_merged(folder_.string(), m, false, &err));
  EXPECT_NE(err.find("--force"), std::string::npos);
  EXPECT_EQ(slurp(folder_ / "episodes.csv"), "sentinel");
  // With force: replaced, shards still whole (hard links survive removing the old folder).
  ASSERT_TRUE(write_merged(folder_.string(), m, true, &err)) << err;
  EXPECT_EQ(slurp(folder_ / "episodes.csv"), truth().episodes_csv);
  EXPECT_EQ(slurp(folder_ / "manifest.json"), before);
  ASSERT_TRUE(merge_shards(folder_.string(), &m, &err)) << err;  // the shards still merge
}

TEST_F(MergeTest, AFailedWriteLeavesTheFolderAsItWas) {
  write_all(2);
  MergedFiles m;
  std::string err;
  ASSERT_TRUE(merge_shards(folder_.string(), &m, &err)) << err;
  m.copies.push_back({"trajectories/gone.csv", (root_ / "does-not-exist.csv").string(), std::string(64, '0')});
  EXPECT_FALSE(write_merged(folder_.string(), m, false, &err));
  EXPECT_FALSE(fs::exists(folder_ / "episodes.csv"));
  EXPECT_FALSE(fs::exists(folder_ / "manifest.json"));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(root_)) entries += e.path() != folder_;
  EXPECT_EQ(entries, 0) << "staging folder left behind";
  for (const auto& e : fs::directory_iterator(folder_)) EXPECT_EQ(e.path().filename(), "shards");
}

TEST_F(MergeTest, StaleStagingOfAKilledMergeIsRemoved) {
  write_all(2);
  // pid 999999999 cannot exist (pid_max <= 2^22).
  fs::create_directories(root_ / ".mergetest.merge-999999999" / "x");
  MergedFiles m;
  std::string err;
  ASSERT_TRUE(merge_shards(folder_.string(), &m, &err)) << err;
  ASSERT_TRUE(write_merged(folder_.string(), m, false, &err)) << err;
  EXPECT_FALSE(fs::exists(root_ / ".mergetest.merge-999999999"));
}

TEST_F(MergeTest, MissingShards) {
  write_shard(folder_, Shard{1, 4}, truth());
  write_shard(folder_, Shard{3, 4}, truth());
  const std::string err = merge_error();
  EXPECT_NE(err.find("missing 2 of 4 shards: 2-of-4, 4-of-4"), std::string::npos) << err;
}

TEST_F(MergeTest, NoShardsAtAll) {
  EXPECT_NE(merge_error().find("no shards/ folder"), std::string::npos);
  fs::create_directories(folder_ / "shards" / ".1-of-2.tmp-123");  // a shard still running
  EXPECT_NE(merge_error().find("no finished shard"), std::string::npos);
}

TEST_F(MergeTest, TwoShardingsAreNotMixed) {
  write_all(2);
  write_shard(folder_, Shard{1, 3}, truth());
  const std::string err = merge_error();
  EXPECT_NE(err.find("more than one sharding: N=2 (2 shards), N=3 (1 shards)"), std::string::npos) << err;
}

TEST_F(MergeTest, ForeignShard) {
  write_all(3);
  write_shard(folder_, Shard{2, 3}, truth(), std::string(64, 'a'));
  // Its manifest's sha does not match its resolved spec...
  EXPECT_NE(merge_error().find("shards/2-of-3: resolved_spec.yaml does not match"), std::string::npos);
  // ...and a shard of another spec (both files consistent) is named as foreign.
  spec::Spec other = truth().spec;
  other.seed = 8;
  const std::string resolved = spec::to_yaml_string(other);
  spit(folder_ / "shards" / "2-of-3" / "resolved_spec.yaml", resolved);
  auto man = nlohmann::json::parse(slurp(folder_ / "shards" / "2-of-3" / "manifest.json"));
  man["spec_sha256"] = sha256_hex(resolved);
  spit(folder_ / "shards" / "2-of-3" / "manifest.json", man.dump(2));
  rehash(folder_ / "shards" / "2-of-3");
  const std::string err = merge_error();
  EXPECT_NE(err.find("shards/2-of-3 is from a different spec than shards/1-of-3"), std::string::npos) << err;
}

// What the shard's manifest records: the sha256 of every file it wrote. An edit a reader could
// not otherwise see (an outcome, an iteration count, a trajectory value) is refused.
TEST_F(MergeTest, EditedFilesAreRefused) {
  const fs::path d = folder_ / "shards" / "1-of-2";
  auto edited = [&](const fs::path& f, const std::string& from, const std::string& to) {
    fs::remove_all(folder_ / "shards");
    write_all(2);
    std::string text = slurp(f);
    const std::size_t at = text.find(from, text.find('\n'));
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    spit(f, text);
    const std::string err = merge_error();
    EXPECT_NE(err.find("shards/1-of-2/" + fs::relative(f, d).generic_string() +
                       " is not the file that shard wrote"), std::string::npos) << err;
  };
  edited(d / "episodes.csv", ",converged,", ",numerical,");  // an outcome
  const Truth& t = truth();
  const std::string iters = "," + std::to_string(t.out.results[0].iterations) + ",";
  edited(d / "episodes.csv", iters, "," + std::to_string(t.out.results[0].iterations + 1) + ",");
  for (const auto& [id, traj] : t.out.trajectories)
    if (Shard{1, 2}.owns(id)) {
      edited(d / "trajectories" / trajectory_filename(t.plan.episodes[id]), "\n1,", "\n1,0");
      break;
    }
}

// The spec hash covers the code of laws from outside the core: the same resolved spec with other
// law code is another spec, and a manifest whose law code does not give its hash is refused.
TEST_F(MergeTest, LawCodeIsPartOfTheSpec) {
  write_all(2);
  const fs::path d = folder_ / "shards" / "2-of-2";
  auto man = nlohmann::json::parse(slurp(d / "manifest.json"));
  man["law_code"] = {{{"entry", "ibvs"}, {"file", "law.py"}, {"sha256", std::string(64, 'b')}}};
  spit(d / "manifest.json", man.dump(2));
  EXPECT_NE(merge_error().find("shards/2-of-2: resolved_spec.yaml does not match the manifest's spec_sha256"),
            std::string::npos);
  man["spec_sha256"] = spec_hash(truth().resolved, {{"ibvs", "law.py", std::string(64, 'b')}});
  spit(d / "manifest.json", man.dump(2));
  const std::string err = merge_error();
  EXPECT_NE(err.find("is from a different spec than shards/1-of-2"), std::string::npos) << err;
  EXPECT_NE(err.find("and the same law code"), std::string::npos) << err;
  EXPECT_NE(spec_hash("x", {}), spec_hash("x", {{"a", "f", std::string(64, 'b')}}));
  EXPECT_EQ(spec_hash("x", {}), sha256_hex("x"));
}

TEST(Manifest, RoundTripsAndRefusesOtherVersions) {
  Manifest m;
  m.name = "n";
  m.version = "1.0";
  m.spec = {{"name", "n"}};
  m.spec_sha256 = std::string(64, 'c');
  m.law_code = {{"e", "f.py", std::string(64, 'd')}};
  m.target_points_m = manifest_target_points(Target{});
  m.episodes = 12;
  m.iterations = 345;
  m.threads = 3;
  m.shard = Manifest::Shard{2, 3, 36};
  m.timings = {1.5, 2.5, 3.5, 4.5};
  m.files = {{"episodes.csv", std::string(64, 'e')}};
  Manifest back;
  std::string err;
  ASSERT_TRUE(read_manifest(manifest_json(m), "m.json", &back, &err)) << err;
  EXPECT_EQ(manifest_json(back), manifest_json(m));
  auto j = nlohmann::json::parse(manifest_json(m));
  j["manifest_version"] = 1;  // the format before the target's points
  EXPECT_FALSE(read_manifest(j.dump(), "m.json", &back, &err));
  EXPECT_NE(err.find("m.json: manifest_version 1, this vsrun reads 2"), std::string::npos) << err;
  j.erase("manifest_version");
  EXPECT_FALSE(read_manifest(j.dump(), "m.json", &back, &err));
  EXPECT_NE(err.find("no manifest_version"), std::string::npos) << err;
  j = nlohmann::json::parse(manifest_json(m));
  j["files"]["episodes.csv"] = "short";
  EXPECT_FALSE(read_manifest(j.dump(), "m.json", &back, &err));
  EXPECT_NE(err.find("malformed"), std::string::npos) << err;
}

// The target's points: the paper's square's corners in the features' order, on the target
// frame's z = 0; a target of its own points, those exactly; a manifest without them, or with
// points that are not three finite numbers each, is refused.
TEST(Manifest, RecordsTheTargetsPoints) {
  Target square;
  square.half_size_m = 0.0254;
  square.depth_m = 0.6;
  const std::vector<std::array<double, 3>> corners = {
      {-0.0254, -0.0254, 0}, {0.0254, -0.0254, 0}, {0.0254, 0.0254, 0}, {-0.0254, 0.0254, 0}};
  EXPECT_EQ(manifest_target_points(square), corners);
  Target grid;
  grid.points_target_m = Target::square_grid(0.1, 3);
  const std::vector<std::array<double, 3>> g = manifest_target_points(grid);
  ASSERT_EQ(g.size(), 9u);
  EXPECT_EQ(g[0], (std::array<double, 3>{-0.1, -0.1, 0}));
  EXPECT_EQ(g[5], (std::array<double, 3>{0.1, 0, 0}));

  Manifest m;
  m.name = "n";
  m.version = "1.0";
  m.spec = {{"name", "n"}};
  m.spec_sha256 = std::string(64, 'c');
  m.target_points_m = g;
  Manifest back;
  std::string err;
  ASSERT_TRUE(read_manifest(manifest_json(m), "m.json", &back, &err)) << err;
  EXPECT_EQ(back.target_points_m, g);
  const nlohmann::json good = nlohmann::json::parse(manifest_json(m));
  for (const char* bad : {"null", "[]", "{}", "{\"points_m\": []}", "{\"points_m\": [[1, 2]]}",
                          "{\"points_m\": [[1, 2, \"x\"]]}", "{\"points_m\": [1, 2, 3]}"}) {
    nlohmann::json j = good;
    j["target"] = nlohmann::json::parse(bad);
    EXPECT_FALSE(read_manifest(j.dump(), "m.json", &back, &err)) << bad;
    EXPECT_NE(err.find("m.json: malformed: 'target' is not {points_m"), std::string::npos) << err;
  }
  nlohmann::json j = good;
  j.erase("target");
  EXPECT_FALSE(read_manifest(j.dump(), "m.json", &back, &err));
  EXPECT_NE(err.find("m.json: malformed: no field 'target'"), std::string::npos) << err;
}

TEST_F(MergeTest, DuplicatedShardFolder) {
  write_all(3);
  // 1-of-3 copied over 3-of-3 (e.g. a botched rsync).
  fs::remove_all(folder_ / "shards" / "3-of-3");
  fs::copy(folder_ / "shards" / "1-of-3", folder_ / "shards" / "3-of-3", fs::copy_options::recursive);
  std::string err = merge_error();
  EXPECT_NE(err.find("shards/3-of-3: its manifest says shard 1 of 3"), std::string::npos) << err;
  // Even with the manifest patched, its rows belong to shard 1.
  auto man = nlohmann::json::parse(slurp(folder_ / "shards" / "3-of-3" / "manifest.json"));
  man["shard"]["index"] = 3;
  spit(folder_ / "shards" / "3-of-3" / "manifest.json", man.dump(2));
  err = merge_error();
  EXPECT_NE(err.find("shards/3-of-3"), std::string::npos) << err;
  EXPECT_NE(err.find("belongs to shard 1 of 3"), std::string::npos) << err;
}

TEST_F(MergeTest, IncompleteShard) {
  write_all(2);
  const fs::path e = folder_ / "shards" / "2-of-2" / "episodes.csv";
  std::string text = slurp(e);
  text.erase(text.rfind('\n', text.size() - 2) + 1);  // drop the last row
  spit(e, text);
  std::string err = merge_error();
  EXPECT_NE(err.find("shards/2-of-2/episodes.csv is not the file that shard wrote"), std::string::npos) << err;
  rehash(e.parent_path());
  err = merge_error();
  EXPECT_NE(err.find("shards/2-of-2/episodes.csv has 11 of its 12 episodes"), std::string::npos) << err;
  fs::remove(folder_ / "shards" / "1-of-2" / "manifest.json");
  err = merge_error();
  EXPECT_NE(err.find("shards/1-of-2: no manifest.json"), std::string::npos) << err;
}

TEST_F(MergeTest, MissingOrExtraTrajectory) {
  write_all(2);
  const Truth& t = truth();
  const auto& [id, traj] = *t.out.trajectories.begin();
  const Shard owner{static_cast<int>(id % 2) + 1, 2};
  const fs::path f = folder_ / "shards" / owner.folder() / "trajectories" / trajectory_filename(t.plan.episodes[id]);
  ASSERT_TRUE(fs::exists(f));
  const std::string bytes = slurp(f);
  fs::remove(f);
  std::string err = merge_error();
  EXPECT_NE(err.find(owner.folder() + ": missing trajectories/" + f.filename().string() +
                     " (listed in its manifest.json)"), std::string::npos) << err;
  rehash(f.parent_path().parent_path());  // a manifest that does not list it either
  EXPECT_NE(merge_error().find("missing trajectories " + f.filename().string()), std::string::npos);
  spit(f, bytes);
  spit(f.parent_path() / "stray.csv", "x");
  err = merge_error();
  EXPECT_NE(err.find("files its manifest.json does not list: "), std::string::npos) << err;
  EXPECT_NE(err.find("trajectories/stray.csv"), std::string::npos) << err;
  rehash(f.parent_path().parent_path());
  EXPECT_NE(merge_error().find("trajectories the spec does not record: stray.csv"), std::string::npos);
}

TEST_F(MergeTest, MalformedManifestIsAnErrorNotACrash) {
  write_all(2);
  auto man = nlohmann::json::parse(slurp(folder_ / "shards" / "2-of-2" / "manifest.json"));
  man["episodes"] = "twelve";
  spit(folder_ / "shards" / "2-of-2" / "manifest.json", man.dump(2));
  EXPECT_NE(merge_error().find("malformed"), std::string::npos);
  spit(folder_ / "shards" / "2-of-2" / "manifest.json", "{");
  EXPECT_NE(merge_error().find("not valid JSON"), std::string::npos);
}

TEST_F(MergeTest, StrayEntryInShards) {
  write_all(2);
  spit(folder_ / "shards" / "notes.txt", "x");
  EXPECT_NE(merge_error().find("shards/notes.txt is not a shard folder"), std::string::npos);
}

TEST(ShardArgs, BadShardArgumentsAreRefused) {
  Shard s;
  std::string err;
  for (const char* bad : {"0/4", "5/4", "4", "a/b", "1/0", "-1/2", "1/2x", "", "1/2000000"})
    EXPECT_FALSE(parse_shard(bad, &s, &err)) << bad;
  ASSERT_TRUE(parse_shard("3/4", &s, &err)) << err;
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 4);
  // Round robin: every episode in exactly one shard.
  for (int n : {1, 3, 7})
    for (std::int64_t i = 0; i < 50; ++i) {
      int owners = 0;
      for (int k = 1; k <= n; ++k) owners += Shard{k, n}.owns(i);
      EXPECT_EQ(owners, 1);
    }
}

TEST(ShardArgs, SlurmEnvironment) {
  Shard s;
  std::string err;
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::unsetenv("SLURM_ARRAY_TASK_MIN");
  ::unsetenv("SLURM_ARRAY_TASK_MAX");
  ::unsetenv("SLURM_ARRAY_TASK_COUNT");
  EXPECT_FALSE(parse_shard("slurm", &s, &err));
  EXPECT_NE(err.find("SLURM_ARRAY_TASK_ID is not set"), std::string::npos);
  ::setenv("SLURM_ARRAY_TASK_ID", "5", 1);
  ::setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
  ::setenv("SLURM_ARRAY_TASK_MAX", "8", 1);
  ASSERT_TRUE(parse_shard("slurm", &s, &err)) << err;
  EXPECT_EQ(s.index, 5);
  EXPECT_EQ(s.count, 8);
  ::unsetenv("SLURM_ARRAY_TASK_MIN");
  ::unsetenv("SLURM_ARRAY_TASK_MAX");
  ::setenv("SLURM_ARRAY_TASK_ID", "0", 1);
  ::setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
  ASSERT_TRUE(parse_shard("slurm", &s, &err)) << err;
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 3);
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::unsetenv("SLURM_ARRAY_TASK_COUNT");
}

}  // namespace
}  // namespace vs

namespace vs {
namespace {

// A shard's files are read as regular files only (never through a link, never a FIFO or a
// device, which would be read forever or waited on), and an interrupt ends the merge.
TEST_F(MergeTest, LinkedFifoOrDeviceFilesAreRefusedAtOnce) {
  write_all(2);
  const fs::path m = folder_ / "shards" / "2-of-2" / "manifest.json";
  const std::string real = slurp(m);
  const struct {
    const char* name;
    std::function<void()> plant;
    const char* why;
  } cases[] = {
      {"zero", [&] { fs::create_symlink("/dev/zero", m); }, "symbolic link"},
      {"fifo", [&] { ASSERT_EQ(::mkfifo(m.c_str(), 0644), 0); }, "not a regular file"},
      {"link", [&] {
         spit(root_ / "elsewhere.json", real);
         fs::create_symlink(root_ / "elsewhere.json", m);
       }, "symbolic link"},
  };
  for (const auto& c : cases) {
    fs::remove(m);
    c.plant();
    const auto t0 = std::chrono::steady_clock::now();
    const std::string err = merge_error();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
    EXPECT_NE(err.find("shards/2-of-2: cannot read"), std::string::npos) << c.name << ": " << err;
    EXPECT_NE(err.find(c.why), std::string::npos) << c.name << ": " << err;
  }
  fs::remove(m);
  spit(m, real);
  MergedFiles merged;
  std::string err;
  const std::atomic<bool> stop{true};
  EXPECT_FALSE(merge_shards(folder_.string(), &merged, &err, &stop));
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
  EXPECT_TRUE(merged.contents.empty());
  EXPECT_TRUE(merge_shards(folder_.string(), &merged, &err)) << err;  // and whole again
}

}  // namespace
}  // namespace vs
