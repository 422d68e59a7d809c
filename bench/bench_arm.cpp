// Cost of one servo iteration on the simulated PUMA 560 (target: < 0.5 ms): the plant
// alone (twist -> DLS joint rates -> 33 ODE steps at 1 kHz -> read back), the rendered camera
// alone (render 4 dots into 640x480, segment, centroids), a whole IBVS iteration on the arm, and
// whole episodes on the paper's square and on a 3x3 grid (the cost of N points).
#include <benchmark/benchmark.h>

#include "camera/rendered_camera.h"
#include "control/controller.h"
#include "episode/episode.h"
#include "plant/puma560_plant.h"
#include "scene/task.h"

namespace {

vs::Intrinsics experiment_camera() {
  vs::Intrinsics K;
  K.focal_px = 1200.0;
  K.u0_px = 319.5;
  K.v0_px = 239.5;
  K.width_px = 640;
  K.height_px = 480;
  return K;
}

// A small oscillating twist keeps the arm moving near the goal for any number of iterations.
vs::Twist wobble(long k) {
  const double s = (k / 30) % 2 == 0 ? 1.0 : -1.0;
  return {Eigen::Vector3d(0.001, -0.0005, 0.001) * s, Eigen::Vector3d(0.002, 0.001, -0.003) * s};
}

void BM_ArmApply(benchmark::State& state) {
  vs::Puma560Plant arm;
  arm.reset(vs::Pose::Identity());
  long k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm.apply(wobble(k++)));
    benchmark::DoNotOptimize(arm.camera());
  }
  state.counters["physics_steps"] = arm.physics_steps_per_frame();
}
BENCHMARK(BM_ArmApply)->Unit(benchmark::kMicrosecond);

void BM_RenderedCameraMeasure(benchmark::State& state) {
  vs::RenderConfig cfg;
  cfg.noise_sigma_grey = static_cast<double>(state.range(0));
  vs::RenderedCamera cam(experiment_camera(), cfg);
  cam.reset(1);
  const vs::Target target{0.0254, 0.60};
  vs::Task task;
  task.kind = vs::TaskKind::kOpticalAxisRotation;
  const vs::Points3 P =
      vs::points_in_camera(target.points_goal(), vs::initial_camera_pose(task, 30, target));
  vs::Features truth, measured;
  for (auto _ : state) benchmark::DoNotOptimize(cam.measure(P, &truth, &measured));
}
BENCHMARK(BM_RenderedCameraMeasure)->Arg(0)->Arg(8)->Unit(benchmark::kMicrosecond);

// measure + IBVS command + arm step: what one iteration of run_episode costs on the arm.
void BM_ArmIbvsIteration(benchmark::State& state) {
  const vs::Target target{0.0254, 0.60};
  vs::Puma560Plant arm;
  vs::RenderedCamera cam(experiment_camera());
  vs::ControllerOptions opts;
  opts.intrinsics = experiment_camera();
  opts.gains = vs::Gains::Constant(0.15);
  auto ibvs = vs::make_controller("ibvs", opts);
  vs::Goal goal;
  const vs::Points3 Pg = target.points_goal();
  for (int i = 0; i < vs::kNumPoints; ++i) goal.px.col(i) = opts.intrinsics.project(Pg.col(i));
  goal.z_m = Pg.row(2).transpose();
  ibvs->reset(goal);
  vs::Task task;
  task.kind = vs::TaskKind::kOpticalAxisRotation;
  const vs::Pose T0 = vs::initial_camera_pose(task, 30, target);
  arm.reset(T0);
  cam.reset(1);
  vs::Observation obs;
  obs.d_hat_m = 0.6;
  int k = 0;
  for (auto _ : state) {
    const vs::Points3 P = vs::points_in_camera(Pg, arm.camera());
    vs::Features truth, measured;
    if (cam.measure(P, &truth, &measured) != vs::SenseStatus::kOk ||
        vs::max_error_px(measured, vs::Features(goal.px)) < 1.0 || k > 300) {
      state.PauseTiming();  // converged (or lost): start the episode again
      arm.reset(T0);
      k = 0;
      state.ResumeTiming();
      continue;
    }
    obs.px = measured;
    obs.z_hat_m = P.row(2).transpose();
    obs.iteration = k++;
    vs::Twist tw;
    ibvs->command(obs, goal, &tw);
    benchmark::DoNotOptimize(arm.apply(tw));
  }
}
BENCHMARK(BM_ArmIbvsIteration)->Unit(benchmark::kMicrosecond);

}  // namespace

// One whole IBVS episode on the arm through the servo loop (run_episode: reset by IK, then
// render, detect, match, command, 33 ODE steps per iteration until converged), 30 deg about the
// optical axis, on the paper's 5.08 cm square (arg 0) or an n x n grid on it (arg n); the
// counter per_iteration is the episodes' CPU time over their iterations.
void BM_ArmEpisodeOnTarget(benchmark::State& state) {
  vs::EpisodeSetup setup;
  setup.target = vs::Target{0.0254, 0.60};
  const int n = static_cast<int>(state.range(0));
  if (n > 0) setup.target.points_target_m = vs::Target::square_grid(0.0254, n);
  setup.halt.converged_on = vs::HaltRules::ErrorNorm::kMax;
  setup.halt.converged_px = 1.0;
  setup.halt.steady_px = 0.5;
  setup.halt.steady_window = 10;
  setup.halt.max_iterations = 500;
  vs::Puma560Plant arm;
  vs::RenderedCamera cam(experiment_camera());
  vs::ControllerOptions opts;
  opts.intrinsics = experiment_camera();
  opts.gains = vs::Gains::Constant(0.15);
  auto ibvs = vs::make_controller("ibvs", opts);
  vs::Task task;
  task.kind = vs::TaskKind::kOpticalAxisRotation;
  vs::Episode ep;
  ep.controller = "ibvs";
  ep.seed = 1;
  ep.T_goal_cam_initial = vs::initial_camera_pose(task, 30, setup.target);
  long iterations = 0;
  for (auto _ : state) {
    const vs::EpisodeResult r = vs::run_episode(ep, setup, *ibvs, arm, cam, nullptr);
    if (!vs::is_success(r.outcome)) state.SkipWithError("the episode did not converge");
    iterations += r.iterations;
  }
  state.counters["points"] = setup.target.size();
  state.counters["iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  state.counters["per_iteration"] = benchmark::Counter(
      static_cast<double>(iterations), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ArmEpisodeOnTarget)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);
