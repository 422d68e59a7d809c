// What keeps a run safe beside other runs and quick to stop: one exclusion per study with its
// shards side by side (sweep/shard_lock.h), journal names no other study shares, writing that
// stops on an interrupt, trajectories streamed to their files, and the arm and its rendered
// camera checking the interrupt flag inside one iteration.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "camera/rendered_camera.h"
#include "plant/puma560_plant.h"
#include "results/results_dir.h"
#include "results/tables.h"
#include "scene/target.h"
#include "sweep/shard_lock.h"
#include "sweep/sweep.h"
#include "sweep/trajectory_stream.h"
#include "test_camera.h"

namespace vs {
namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("vs_run_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

Shard shard(int k, int n) { return Shard{k, n}; }

TEST(StudyFiles, NoStudyNamesAnotherStudysShardFiles) {
  // Study `a.3-of-8` against shard 3/8 of study `a` (once the same journal and lock), and
  // every other pairing of valid names and shards: each (name, shard) has files of its own.
  const std::vector<std::string> names = {"a", "a.3-of-8", "a.3", "a-3-of-8", "a.1-of-1",
                                          "a.1-of-2", "3-of-8", "a_3-of-8"};
  const std::vector<Shard> shards = {shard(1, 1), shard(1, 2), shard(2, 2), shard(3, 8)};
  std::set<std::string> journals, stems;
  for (const std::string& n : names)
    for (const Shard& s : shards) {
      EXPECT_TRUE(journals.insert(journal_path("R", n, s)).second) << n << " " << s.folder();
      EXPECT_TRUE(stems.insert(study_file_stem(n, s)).second) << n << " " << s.folder();
    }
  EXPECT_EQ(journal_path("R", "a", shard(1, 1)), "R/.a.journal");  // a whole run's, as before
}

TEST(SweepLock, WholeRunsAndMergesExcludeEveryShardWhileShardsRunSideBySide) {
  const std::string root = scratch("locks");
  using R = SweepLock::Result;
  std::string err;
  {
    SweepLock whole;
    ASSERT_EQ(whole.acquire(root, "c4", shard(1, 1), &err), R::kHeld) << err;
    SweepLock s1, merge;
    EXPECT_EQ(s1.acquire(root, "c4", shard(1, 2), &err), R::kBusy);  // the issue's reproduction
    EXPECT_NE(err.find("PID " + std::to_string(::getpid())), std::string::npos) << err;
    EXPECT_EQ(merge.acquire(root, "c4", shard(1, 1), &err), R::kBusy);
    SweepLock other;  // another study is not excluded
    EXPECT_EQ(other.acquire(root, "c4.1-of-2", shard(1, 1), &err), R::kHeld) << err;
  }
  {
    SweepLock s1, s2, again, whole;
    ASSERT_EQ(s1.acquire(root, "c4", shard(1, 2), &err), R::kHeld) << err;
    ASSERT_EQ(s2.acquire(root, "c4", shard(2, 2), &err), R::kHeld) << err;  // side by side
    EXPECT_EQ(again.acquire(root, "c4", shard(2, 2), &err), R::kBusy);
    EXPECT_NE(err.find("shard 2-of-2"), std::string::npos) << err;
    EXPECT_EQ(whole.acquire(root, "c4", shard(1, 1), &err), R::kBusy);
    EXPECT_NE(err.find("a run of its shards"), std::string::npos) << err;
  }
  // Every lock released: a whole run takes the study again, and no lock file is left behind.
  {
    SweepLock whole;
    EXPECT_EQ(whole.acquire(root, "c4", shard(1, 1), &err), R::kHeld) << err;
  }
  for (const auto& e : fs::directory_iterator(root)) ADD_FAILURE() << "left behind: " << e.path();
}

TEST(SweepLock, TheLastShardToEndRemovesTheStudyLock) {
  const std::string root = scratch("last");
  std::string err;
  auto s1 = std::make_unique<SweepLock>(), s2 = std::make_unique<SweepLock>();
  ASSERT_EQ(s1->acquire(root, "x", shard(1, 2), &err), SweepLock::Result::kHeld) << err;
  ASSERT_EQ(s2->acquire(root, "x", shard(2, 2), &err), SweepLock::Result::kHeld) << err;
  s1.reset();  // shard 2 still runs: its shared lock stays on the file at the path
  EXPECT_TRUE(fs::exists(root + "/.x.lock"));
  SweepLock whole;
  EXPECT_EQ(whole.acquire(root, "x", shard(1, 1), &err), SweepLock::Result::kBusy);
  s2.reset();
  EXPECT_FALSE(fs::exists(root + "/.x.lock"));
  EXPECT_EQ(whole.acquire(root, "x", shard(1, 1), &err), SweepLock::Result::kHeld) << err;
}

TEST(SweepLock, LinksAreRefusedAndSystemFailuresAreNotUsageErrors) {
  const std::string root = scratch("refused");
  std::string err;
  fs::create_symlink("/tmp/victim", root + "/.l.lock");
  SweepLock link;
  EXPECT_EQ(link.acquire(root, "l", shard(1, 1), &err), SweepLock::Result::kRefused);
  EXPECT_FALSE(fs::exists("/tmp/victim"));
  std::ofstream(root + "/file") << "x";
  SweepLock under_a_file;  // a file where the results root goes: the user's to move
  EXPECT_EQ(under_a_file.acquire(root + "/file/sub", "l", shard(1, 1), &err),
            SweepLock::Result::kRefused);
}

std::vector<Episode> many_episodes(std::size_t n, std::vector<EpisodeResult>* results) {
  std::vector<Episode> eps(n);
  for (std::size_t i = 0; i < n; ++i) {
    eps[i].id = static_cast<std::int64_t>(i);
    eps[i].controller = "ibvs";
    eps[i].task = "optical_axis_rotation";
    eps[i].magnitude = static_cast<double>(i / 10);
    eps[i].trial = static_cast<int>(i % 10);
  }
  results->assign(n, EpisodeResult{});
  return eps;
}

TEST(Tables, WritingStopsOnAnInterrupt) {
  // 500,000 episodes: an interrupt while episodes.csv and summary.csv are formatted stops them
  // within a few thousand rows (the caller then discards them), on one thread or several.
  std::vector<EpisodeResult> results;
  const std::vector<Episode> eps = many_episodes(500000, &results);
  const std::atomic<bool> stop{true};
  for (int threads : {1, 2}) {
    const std::string csv = episodes_csv(eps, results, nullptr, threads, &stop);
    EXPECT_LT(std::count(csv.begin(), csv.end(), '\n'), 4096 * 2 + 1) << threads << " threads";
  }
  std::ostringstream sum;
  write_summary_csv(sum, eps, results, nullptr, &stop);
  const std::string summary = sum.str();
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 1);  // the header alone
  const std::atomic<bool> go_on{false};
  const std::string all = episodes_csv(eps, results, nullptr, 2, &go_on);
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 500001);
}

spec::Spec recorded_spec() {
  spec::Spec s;
  s.name = "t";
  s.task.kind = TaskKind::kOpticalAxisRotation;
  s.task.magnitudes.values = {30, 90};
  s.servo().controllers = {"ibvs"};
  s.noise.sigma_px.values = {0.0, 0.5};
  s.noise.trials = 2;
  s.servo().gains.explicit_gains["ibvs"] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  s.servo().record = {spec::EpisodeSelector{}};  // every episode
  return s;
}

TEST(Sweep, TrajectoriesStreamedToTheirFilesAreTheTablesBytes) {
  const SweepPlan plan = make_plan(recorded_spec());
  const SweepOutput kept = run_sweep(plan, SweepRunOptions{});
  const std::string folder = scratch("traj") + "/trajectories";
  SweepRunOptions o;
  o.threads = 2;
  o.trajectory_folder = folder;
  const SweepOutput streamed = run_sweep(plan, o);
  ASSERT_TRUE(streamed.trajectory_error.empty()) << streamed.trajectory_error;
  EXPECT_TRUE(streamed.trajectories.empty());  // no row kept in memory
  ASSERT_EQ(streamed.trajectory_files.size(), plan.episodes.size());
  for (const auto& [id, traj] : kept.trajectories) {
    const std::string name = trajectory_filename(plan.episodes[id]);
    std::ostringstream expected;
    write_trajectory_csv(expected, traj);
    std::ifstream f(folder + "/" + name, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_EQ(bytes, expected.str()) << name;
    EXPECT_EQ(streamed.trajectory_files.at(name), sha256_hex(expected.str())) << name;
  }
}

TEST(Sweep, ATrajectoryThatCannotBeWrittenStopsTheSweepWithTheReason) {
  const SweepPlan plan = make_plan(recorded_spec());
  const std::string root = scratch("traj_fail");
  std::ofstream(root + "/trajectories") << "a file where the folder goes";
  SweepRunOptions o;
  o.trajectory_folder = root + "/trajectories";
  const SweepOutput out = run_sweep(plan, o);
  EXPECT_NE(out.trajectory_error.find("trajectories"), std::string::npos) << out.trajectory_error;
  EXPECT_TRUE(out.interrupted);
}

TEST(Puma560Plant, AnInterruptEndsAFrameBetweenPhysicsSteps) {
  // 20,000 physics steps a frame: interrupted, the frame ends before the arm has moved.
  Puma560Config cfg;
  cfg.frame_period_s = 0.2;
  cfg.physics_dt_s = 1e-5;
  const Twist tw{Eigen::Vector3d(0.002, -0.001, 0.003), Eigen::Vector3d(0.01, -0.005, 0.02)};
  for (bool interrupted : {false, true}) {
    Puma560Plant arm(cfg);
    ASSERT_EQ(arm.reset(Pose::Identity()), StepStatus::kOk);
    const std::atomic<bool> stop{interrupted};
    arm.set_cancel(&stop);
    const Pose before = arm.camera();
    arm.apply(tw);
    const double moved_m = (arm.camera().t - before.t).norm();
    if (interrupted)
      EXPECT_EQ(moved_m, 0.0);
    else
      EXPECT_GT(moved_m, 0.5 * tw.v.norm());
  }
}

TEST(RenderedCamera, AnInterruptEndsAFrameUnfinished) {
  // An interrupted frame is a lost one (the episode is discarded); the next frame after the
  // flag is cleared is whole again, with nothing of the cut frame left in the image.
  RenderConfig cfg;
  cfg.noise_sigma_grey = 2;
  RenderedCamera cam(test::experiment_camera(), cfg);
  cam.reset(1);
  const Target target{0.0254, 0.60};
  const Points3 P = points_in_camera(target.points_goal(), Pose::Identity());
  std::atomic<bool> stop{false};
  cam.set_cancel(&stop);
  Features truth, first, measured;
  ASSERT_EQ(cam.measure(P, &truth, &first), SenseStatus::kOk);
  stop = true;
  EXPECT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kFeatureLost);
  stop = false;
  EXPECT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kOk);
  EXPECT_LT((measured - truth).colwise().norm().maxCoeff(), 0.5);
}

}  // namespace
}  // namespace vs
