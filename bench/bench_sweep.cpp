// Whole sweeps, per controller, on 1 and 2 threads: what a paper section costs. A sweep is the
// paper's task 1 (rotation about the optical axis, 30-210 deg every 15) x sigma {0, 0.4, 0.8}
// px x 4 trials = 156 episodes with the true depth, gains tuned by simulation as `gains: auto`
// does (section 3.4), so iteration counts are those of the paper's runs.
//   build/bench/vsbench_micro --benchmark_filter=Sweep
// Counters: us/iter = wall time per servo iteration (all threads together, i.e. throughput),
// us/iter/thread = the same times the thread count (the cost of one iteration on one core),
// episodes/s, iterations/episode.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "spec/spec_yaml.h"
#include "sweep/gain_tuning.h"
#include "sweep/sweep.h"

namespace vs {
namespace {

const SweepPlan& plan_for(const std::string& controller) {
  static std::map<std::string, std::unique_ptr<SweepPlan>> cache;
  auto& p = cache[controller];
  if (p) return *p;
  const std::string yaml =
      "name: bench\n"
      "task: {kind: optical_axis_rotation, magnitudes: {from: 30, to: 210, step: 15}}\n"
      "controllers: [" + controller + "]\n"
      "depth: [true]\n"
      "noise: {sigma_px: [0.0, 0.4, 0.8], trials: 4}\n"
      "gains: auto\n";
  spec::ParseResult r = spec::parse_spec_string(yaml, "bench_sweep");
  if (!r.spec) return *(p = std::make_unique<SweepPlan>());
  p = std::make_unique<SweepPlan>(make_plan(*r.spec));
  ControllerOptions& o = p->setup.controllers.at(controller).options;
  const auto tuned = tune_gains(controller, o, p->setup.episode, GainTuning{});
  for (int k = 0; k < 6; ++k) o.gains(k) = tuned[k].gain;
  return *p;
}

void BM_Sweep(benchmark::State& state) {
  const std::vector<std::string> names = controller_names();
  const std::string controller = names.at(static_cast<std::size_t>(state.range(0)));
  const int threads = static_cast<int>(state.range(1));
  state.SetLabel(controller + " x" + std::to_string(threads));
  const SweepPlan& plan = plan_for(controller);
  if (plan.episodes.empty()) {
    state.SkipWithError("spec did not parse");
    return;
  }
  SweepRunOptions ro;
  ro.threads = threads;
  std::int64_t iterations = 0, episodes = 0;
  for (auto _ : state) {
    const SweepOutput out = run_sweep(plan, ro);
    iterations += out.iterations;
    episodes += out.done;
  }
  using C = benchmark::Counter;
  state.counters["us/iter"] = C(static_cast<double>(iterations), C::kIsRate | C::kInvert, C::OneK::kIs1000);
  state.counters["us/iter/thread"] =
      C(static_cast<double>(iterations) / threads, C::kIsRate | C::kInvert, C::OneK::kIs1000);
  state.counters["episodes/s"] = C(static_cast<double>(episodes), C::kIsRate);
  state.counters["iterations/episode"] =
      C(episodes ? static_cast<double>(iterations) / episodes : 0.0);
}

void sweep_args(benchmark::internal::Benchmark* b) {
  const int n = static_cast<int>(controller_names().size());
  for (int c = 0; c < n; ++c)
    for (int t : {1, 2}) b->Args({c, t});
}
// Real time: the work happens on the sweep's worker threads, not on the benchmark's thread.
BENCHMARK(BM_Sweep)->Apply(sweep_args)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vs
