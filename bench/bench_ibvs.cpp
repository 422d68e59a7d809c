// IBVS costs: one servo iteration (project, interaction matrix, pseudo-inverse, pose update)
// and whole episodes of the paper's task 1.
//   build/bench/vsbench_micro --benchmark_filter=Ibvs
#include <benchmark/benchmark.h>

#include "camera/sensor.h"
#include "control/controller.h"
#include "episode/episode.h"
#include "plant/kinematic_plant.h"
#include "scene/task.h"

namespace vs {
namespace {

void BM_IbvsIteration(benchmark::State& state) {
  const Target target;
  const Points3 P = target.points_goal();
  const Intrinsics K;
  ControllerOptions o;
  o.gains = Gains::Constant(0.1);
  auto ctrl = make_controller("ibvs", o);
  Goal goal;
  for (int i = 0; i < kNumPoints; ++i) goal.px.col(i) = K.project(P.col(i));
  goal.z_m = P.row(2).transpose();
  ctrl->reset(goal);
  KinematicPlant plant;
  Task task;
  plant.reset(initial_camera_pose(task, 60, target));
  Observation obs;
  obs.d_hat_m = 1.4;
  obs.iteration = 0;
  for (auto _ : state) {
    const Points3 Pc = points_in_camera(P, plant.camera());
    for (int i = 0; i < kNumPoints; ++i) obs.px.col(i) = K.project(Pc.col(i));
    obs.z_hat_m = Pc.row(2).transpose();
    Twist tw;
    ctrl->command(obs, goal, &tw);
    // Keep the camera near the start so every iteration does the same work.
    tw.v *= 1e-6;
    tw.w *= 1e-6;
    plant.apply(tw);
    benchmark::DoNotOptimize(tw);
  }
}
BENCHMARK(BM_IbvsIteration);

void BM_IbvsEpisode(benchmark::State& state) {
  const double magnitude = static_cast<double>(state.range(0));
  EpisodeSetup setup;
  ControllerOptions o;
  o.gains << 0.125, 0.125, 0.058, 0.15, 0.15, 0.084;  // close to gains: auto
  auto ctrl = make_controller("ibvs", o);
  KinematicPlant plant;
  IdealCamera cam(Intrinsics{}, 0.5);
  Episode ep;
  Task task;
  ep.T_goal_cam_initial = initial_camera_pose(task, magnitude, setup.target);
  std::int64_t iterations = 0;
  for (auto _ : state) {
    const EpisodeResult r = run_episode(ep, setup, *ctrl, plant, cam, nullptr);
    iterations += r.iterations + 1;
  }
  state.counters["iterations/episode"] =
      benchmark::Counter(static_cast<double>(iterations) / state.iterations());
  state.counters["us/iteration"] = benchmark::Counter(
      static_cast<double>(iterations), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::OneK::kIs1000);
}
BENCHMARK(BM_IbvsEpisode)->Arg(30)->Arg(120)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vs
