// Cost of one control iteration of each controller, and of each homography method, on the
// paper's target seen from task 4 (feature rotation 40 deg) with 0.5 px noise.
//   vsbench_micro --benchmark_filter='Homography|Controller'
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "bench_scene.h"
#include "control/controller.h"
#include "homography/decompose.h"
#include "homography/estimate.h"
#include "homography/tracker.h"

namespace vs {
namespace {

using bench::BenchScene;

void BM_HomographyEstimate(benchmark::State& state, HomographyMethod m,
                           HomographySolver solver = HomographySolver::kReference) {
  const BenchScene s;
  Eigen::Matrix3d H;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimate_homography(s.goal_xy, s.xy, m, &H, solver));
    benchmark::DoNotOptimize(H);
  }
}
BENCHMARK_CAPTURE(BM_HomographyEstimate, linear, HomographyMethod::kLinear);
BENCHMARK_CAPTURE(BM_HomographyEstimate, refined, HomographyMethod::kRefined);
BENCHMARK_CAPTURE(BM_HomographyEstimate, opencv, HomographyMethod::kOpenCV);
BENCHMARK_CAPTURE(BM_HomographyEstimate, linear_closed_form, HomographyMethod::kLinear,
                  HomographySolver::kClosedForm);

void BM_HomographyDecompose(benchmark::State& state, HomographySolver solver) {
  const BenchScene s;
  Eigen::Matrix3d H;
  estimate_homography(s.goal_xy, s.xy, HomographyMethod::kLinear, &H);
  HomographyDecomposition dec;
  for (auto _ : state) {
    decompose_homography(H, Eigen::Vector3d::UnitZ(), &dec, solver);
    benchmark::DoNotOptimize(select_solution(dec, s.goal_xy, s.xy, Eigen::Vector3d::UnitZ()));
  }
}
BENCHMARK_CAPTURE(BM_HomographyDecompose, reference, HomographySolver::kReference);
BENCHMARK_CAPTURE(BM_HomographyDecompose, closed_form, HomographySolver::kClosedForm);

void BM_HomographyPipeline(benchmark::State& state, HomographyMethod m) {
  const BenchScene s;
  HomographyTracker tr(m, FirstNormal::kGoalAxis);
  tr.reset(Eigen::Vector3d::UnitZ());
  Eigen::Matrix3d H;
  PlanarMotion mo;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tr.update(s.goal_xy, s.xy, &H, &mo));
    benchmark::DoNotOptimize(mo);
  }
}
BENCHMARK_CAPTURE(BM_HomographyPipeline, linear, HomographyMethod::kLinear);
BENCHMARK_CAPTURE(BM_HomographyPipeline, refined, HomographyMethod::kRefined);
BENCHMARK_CAPTURE(BM_HomographyPipeline, opencv, HomographyMethod::kOpenCV);

// One command() of a controller: everything it computes per iteration.
void run_command(benchmark::State& state, const std::string& name, const std::string& homography,
                 const std::string& solver = "reference") {
  const BenchScene s;
  ControllerOptions o;
  o.gains = Gains::Constant(0.15);
  o.homography = homography;
  o.homography_solver = solver;
  const std::unique_ptr<Controller> c = make_controller(name, o);
  if (!c) {
    state.SkipWithError("unknown controller");
    return;
  }
  Goal goal;
  goal.px = s.goal_px;
  goal.z_m = Depths::Constant(1.4);
  c->reset(goal);
  Observation obs{s.px, s.z_m, 1.4, 1};
  Twist tw;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c->command(obs, goal, &tw));
    benchmark::DoNotOptimize(tw);
  }
}
void BM_ControllerCommand(benchmark::State& state, const std::string& name) {
  run_command(state, name, "linear");
}
void BM_ControllerCommandRefined(benchmark::State& state, const std::string& name) {
  run_command(state, name, "refined");
}
BENCHMARK_CAPTURE(BM_ControllerCommand, ibvs, std::string("ibvs"));
BENCHMARK_CAPTURE(BM_ControllerCommand, hvs, std::string("hvs"));
BENCHMARK_CAPTURE(BM_ControllerCommand, 2.5d, std::string("2.5d"));
BENCHMARK_CAPTURE(BM_ControllerCommand, kd, std::string("kd"));
BENCHMARK_CAPTURE(BM_ControllerCommand, pcsh, std::string("pcsh"));

BENCHMARK_CAPTURE(BM_ControllerCommandRefined, hvs, std::string("hvs"));
BENCHMARK_CAPTURE(BM_ControllerCommandRefined, 2.5d, std::string("2.5d"));
BENCHMARK_CAPTURE(BM_ControllerCommandRefined, kd, std::string("kd"));

// homography_solver: closed_form (not the default; docs/PERFORMANCE.md).
void BM_ControllerCommandClosedForm(benchmark::State& state, const std::string& name) {
  run_command(state, name, "linear", "closed_form");
}
BENCHMARK_CAPTURE(BM_ControllerCommandClosedForm, hvs, std::string("hvs"));
BENCHMARK_CAPTURE(BM_ControllerCommandClosedForm, 2.5d, std::string("2.5d"));
BENCHMARK_CAPTURE(BM_ControllerCommandClosedForm, kd, std::string("kd"));

}  // namespace
}  // namespace vs
