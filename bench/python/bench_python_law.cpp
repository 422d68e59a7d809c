// What a Python law costs per servo iteration, against the built-in IBVS (docs/PERFORMANCE.md,
// "Python laws"): command() of
//   cxx_ibvs_mean     the built-in ibvs with interaction: mean (C++, Eigen)
//   python_constant   bench/python/constant_twist.py: returns a constant twist, so its time is
//                     the bridge's own (GIL, numpy arrays in, the twist out)
//   python_mean_ibvs  examples/python/mean_ibvs.py: the same law as cxx_ibvs_mean in numpy
// on the paper's target (task 4, 40 deg, 0.5 px noise), one thread; and the constant law on
// N threads at once (the GIL serializes the calls; what N threads of Python calls cost).
//   build/bench/python/vsbench_python --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "bench_scene.h"
#include "control/controller.h"
#include "python_law.h"

namespace vs {
namespace {

struct Scene {
  Goal goal;
  Observation obs;
  Scene() {
    const bench::BenchScene s;
    goal.px = s.goal_px;
    goal.z_m = s.z_goal_m;
    goal.distance_m = s.distance_goal_m;
    obs.px = s.px;
    obs.z_hat_m = s.z_m;
    obs.d_hat_m = goal.distance_m;
    obs.iteration = 0;
  }
};

ControllerOptions options() {
  ControllerOptions o;
  o.gains = Gains::Constant(0.1);
  o.interaction = "mean";
  return o;
}

std::unique_ptr<Controller> make(const std::string& which) {
  if (which == "cxx_ibvs_mean") return make_controller("ibvs", options());
  python::LawSource src;
  src.entry = which;
  src.where = "bench";
  src.params_json = "{}";
  src.base_dir = VS_SOURCE_DIR;
  src.target = which == "python_constant" ? "bench/python/constant_twist.py:ConstantTwist"
                                          : "examples/python/mean_ibvs.py:MeanIbvs";
  const std::string why = python::check_law(src);
  if (!why.empty()) throw std::runtime_error(why);
  return python::make_law(src, options());
}

void BM_Command(benchmark::State& state, const std::string& which) {
  const Scene s;
  std::unique_ptr<Controller> c = make(which);
  c->reset(s.goal);
  Twist t;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c->command(s.obs, s.goal, &t));
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK_CAPTURE(BM_Command, cxx_ibvs_mean, std::string("cxx_ibvs_mean"));
BENCHMARK_CAPTURE(BM_Command, python_constant, std::string("python_constant"));
BENCHMARK_CAPTURE(BM_Command, python_mean_ibvs, std::string("python_mean_ibvs"));

// One law per thread, as in a sweep: the calls are serialized by the GIL.
void BM_CommandThreads(benchmark::State& state) {
  const Scene s;
  static thread_local std::unique_ptr<Controller> c;
  if (!c) c = make("python_constant");
  c->reset(s.goal);
  Twist t;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c->command(s.obs, s.goal, &t));
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_CommandThreads)->ThreadRange(1, 2)->UseRealTime();

}  // namespace
}  // namespace vs

BENCHMARK_MAIN();
