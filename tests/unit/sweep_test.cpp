// Sweeps: the grid, seeds independent of controller and thread count, identical results on
// 1 and N threads.
#include <gtest/gtest.h>

#include <sstream>

#include "results/tables.h"
#include "sweep/seeding.h"
#include "sweep/sweep.h"

namespace vs {
namespace {

spec::Spec small_spec() {
  spec::Spec s;
  s.name = "t";
  s.task.kind = TaskKind::kOpticalAxisRotation;
  s.task.magnitudes.values = {30, 90, 150};
  s.servo().controllers = {"ibvs"};
  s.servo().depth = {DepthMode::kTrue, DepthMode::kGoal};
  s.noise.sigma_px.values = {0.0, 0.5};
  s.noise.trials = 3;
  s.servo().gains.explicit_gains["ibvs"] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  return s;
}

std::string episodes_csv(const SweepPlan& plan, const SweepOutput& out) {
  std::ostringstream os;
  write_episodes_csv(os, plan.episodes, out.results, nullptr);
  // wall_us is the one column allowed to differ: blank it.
  std::istringstream in(os.str());
  std::string line, all;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
    if (cols.size() > 13) cols[13] = "-";
    for (std::size_t i = 0; i < cols.size(); ++i) all += (i ? "," : "") + cols[i];
    all += "\n";
  }
  return all;
}

TEST(Sweep, GridOrderAndSize) {
  const SweepPlan plan = make_plan(small_spec());
  ASSERT_EQ(plan.episodes.size(), 3u * 2 * 2 * 3);
  EXPECT_EQ(plan.episodes[0].magnitude, 30);
  EXPECT_EQ(plan.episodes[0].depth, DepthMode::kTrue);
  EXPECT_EQ(plan.episodes[1].trial, 1);
  EXPECT_EQ(plan.episodes[3].sigma_px, 0.5);
  for (std::size_t i = 0; i < plan.episodes.size(); ++i) EXPECT_EQ(plan.episodes[i].id, (int64_t)i);
}

TEST(Sweep, SeedsDependOnTheCellNotOnTheController) {
  spec::Spec a = small_spec();
  a.servo().controllers = {"ibvs", "ibvs2"};  // names only matter for the grid here
  const SweepPlan plan = make_plan(a);
  const std::size_t per = plan.episodes.size() / 2;
  for (std::size_t i = 0; i < per; ++i) EXPECT_EQ(plan.episodes[i].seed, plan.episodes[i + per].seed);
  // ...and differ between cells and trials.
  EXPECT_NE(plan.episodes[0].seed, plan.episodes[1].seed);
  EXPECT_NE(episode_seed(2003, 30, DepthMode::kTrue, 0.1, 0),
            episode_seed(2003, 30, DepthMode::kGoal, 0.1, 0));
  // A grid value typed as 0.1 and one computed as 0.3 - 0.2 give the same seed.
  EXPECT_EQ(episode_seed(1, 0.1, DepthMode::kTrue, 0.3 - 0.2, 0),
            episode_seed(1, 0.1, DepthMode::kTrue, 0.1, 0));
}

TEST(Sweep, SameResultsOnOneOrManyThreads) {
  const SweepPlan plan = make_plan(small_spec());
  SweepRunOptions one, many;
  one.threads = 1;
  many.threads = 4;
  const SweepOutput a = run_sweep(plan, one), b = run_sweep(plan, many);
  ASSERT_FALSE(a.interrupted);
  EXPECT_EQ(episodes_csv(plan, a), episodes_csv(plan, b));
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(Sweep, ControllerOrderDoesNotChangeAnEpisode) {
  // The same episode gives the same numbers whichever controllers run beside it.
  spec::Spec a = small_spec();
  a.servo().controllers = {"ibvs"};
  const SweepPlan pa = make_plan(a);
  const SweepOutput oa = run_sweep(pa, SweepRunOptions{});
  spec::Spec b = small_spec();
  b.servo().controllers = {"ibvs", "ibvs"};  // a second copy first in the queue
  const SweepPlan pb = make_plan(b);
  SweepRunOptions ob;
  ob.threads = 2;
  const SweepOutput rb = run_sweep(pb, ob);
  const std::size_t per = pa.episodes.size();
  for (std::size_t i = 0; i < per; ++i) {
    EXPECT_EQ(oa.results[i].iterations, rb.results[i + per].iterations);
    EXPECT_EQ(oa.results[i].final_error_px, rb.results[i + per].final_error_px);
  }
}

TEST(Sweep, NoiseChangesResultsButTrialsAreReproducible) {
  const SweepPlan plan = make_plan(small_spec());
  const SweepOutput a = run_sweep(plan, SweepRunOptions{}), b = run_sweep(plan, SweepRunOptions{});
  EXPECT_EQ(episodes_csv(plan, a), episodes_csv(plan, b));
  // sigma 0.5, trials 0 and 1 of the first cell differ.
  EXPECT_NE(a.results[3].final_error_px, a.results[4].final_error_px);
}

TEST(Sweep, StopFlagInterrupts) {
  const SweepPlan plan = make_plan(small_spec());
  std::atomic<bool> stop{true};
  SweepRunOptions o;
  o.stop = &stop;
  const SweepOutput out = run_sweep(plan, o);
  EXPECT_TRUE(out.interrupted);
  EXPECT_EQ(out.done, 0);
}

}  // namespace
}  // namespace vs
