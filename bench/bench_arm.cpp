// Cost of one servo iteration on the simulated PUMA 560 (target: < 0.5 ms): the plant
// alone (twist -> DLS joint rates -> 33 ODE steps at 1 kHz -> read back), the rendered camera
// alone (render 4 dots into 640x480, segment, centroids), and a whole IBVS iteration on the arm.
#include <benchmark/benchmark.h>

#include "camera/rendered_camera.h"
#include "control/controller.h"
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
