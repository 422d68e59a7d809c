// vsbench IBVS against ViSP's vpServo IBVS on the same episodes, timed in one run.
//
// The episodes are those of a vsbench spec (default specs/paper/sec4_1: rotation about the
// optical axis, sigma 0..0.8 px; --trials limits the trials per cell), with the gains tuned as
// `gains: auto` does. The ViSP loop is ViSP's own simulation idiom: vpPoint::track(cMo) for the
// projection, vpFeaturePoint (x, y, Z), vpServo EYEINHAND_CAMERA with the CURRENT interaction
// matrix and PSEUDO_INVERSE, lambda = 1 then the per-DOF gains, cMo <- exp(v)^-1 cMo. It sees
// the same pixel noise (vs::PixelNoise, same seed) and halts by the same rules
// (vs::HaltMonitor), so both loops compute the same episodes; the agreement of outcomes and
// iteration counts is printed as a check that they do.
//   vsbench_visp [SPEC] [--trials N] [--repeat R]
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPoint.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "episode/halting.h"
#include "plant/kinematic_plant.h"
#include "spec/spec_yaml.h"
#include "sweep/gain_tuning.h"
#include "sweep/sweep.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Result {
  vs::Outcome outcome;
  int iterations;
};

vpHomogeneousMatrix to_visp(const vs::Pose& T) {
  vpHomogeneousMatrix M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M[r][c] = T.R(r, c);
    M[r][3] = T.t(r);
  }
  return M;
}

// One IBVS episode with ViSP doing the vision and control: the same loop as
// core/episode/run_episode.cpp (measure, halting rules, command, move) for the true depth.
class VispIbvs {
 public:
  VispIbvs(const vs::SweepPlan& plan, const vs::Gains& gains) : setup_(plan.setup.episode), gains_(gains) {
    K_ = plan.setup.controllers.begin()->second.options.intrinsics;
    const vs::Points3 P = setup_.target.points_goal();
    for (int i = 0; i < vs::kNumPoints; ++i) {
      points_[i].setWorldCoordinates(P(0, i), P(1, i), P(2, i));
      goal_px_.col(i) = K_.project(P.col(i));
      sd_[i].buildFrom(P(0, i) / P(2, i), P(1, i) / P(2, i), P(2, i));
    }
    task_.setServo(vpServo::EYEINHAND_CAMERA);
    task_.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
    task_.setLambda(1.0);
    for (int i = 0; i < vs::kNumPoints; ++i) task_.addFeature(s_[i], sd_[i]);
  }

  Result run(const vs::Episode& ep) {
    vs::HaltMonitor monitor(setup_.halt);
    vs::PixelNoise noise(ep.sigma_px, ep.seed);
    vpHomogeneousMatrix cMo = to_visp(ep.T_goal_cam_initial.inverse());
    for (int k = 0;; ++k) {
      vs::Features measured;
      vs::Depths z;
      for (int i = 0; i < vs::kNumPoints; ++i) {
        points_[i].track(cMo);
        z(i) = points_[i].get_Z();
        measured(0, i) = K_.focal_px * points_[i].get_x() + K_.u0_px;
        measured(1, i) = K_.focal_px * points_[i].get_y() + K_.v0_px;
      }
      if (k > 0 && (z.array() <= 0).any()) return {vs::Outcome::kDepth, k};
      noise.apply(measured);
      const double distance = cMo.inverse().getTranslationVector().frobeniusNorm();
      if (auto o = monitor.check(k, measured, goal_px_, z, distance, K_)) return {*o, k};
      for (int i = 0; i < vs::kNumPoints; ++i)
        s_[i].buildFrom((measured(0, i) - K_.u0_px) / K_.focal_px,
                        (measured(1, i) - K_.v0_px) / K_.focal_px, z(i));
      vpColVector v = task_.computeControlLaw();  // -L^+ (s - s*), lambda = 1
      for (int j = 0; j < 6; ++j) v[j] *= gains_(j);
      cMo = vpExponentialMap::direct(v).inverse() * cMo;
    }
  }

 private:
  vs::EpisodeSetup setup_;
  vs::Gains gains_;
  vs::Intrinsics K_;
  vpPoint points_[vs::kNumPoints];
  vpFeaturePoint s_[vs::kNumPoints], sd_[vs::kNumPoints];
  vs::Features goal_px_;
  vpServo task_;
};

}  // namespace

int main(int argc, char** argv) {
  std::string spec_path = std::string(VS_SOURCE_DIR) + "/specs/paper/sec4_1_optical_axis_rotation_noise.yaml";
  int trials = 10, repeat = 5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--trials") && i + 1 < argc) trials = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else if (argv[i][0] != '-') spec_path = argv[i];
    else {
      std::fprintf(stderr, "usage: vsbench_visp [SPEC] [--trials N] [--repeat R]\n");
      return 2;
    }
  }
  vs::spec::ParseResult r = vs::spec::parse_spec_file(
      spec_path, {"controllers=[ibvs]", "depth=[true]", "noise.trials=" + std::to_string(trials)});
  for (const auto& e : r.errors) std::fprintf(stderr, "%s\n", e.str().c_str());
  if (!r.spec) return 2;
  vs::SweepPlan plan = vs::make_plan(*r.spec);
  vs::ControllerOptions& o = plan.setup.controllers.at("ibvs").options;
  if (r.spec->servo().gains.automatic && !r.spec->servo().gains.explicit_gains.count("ibvs")) {
    const auto tuned = vs::tune_gains("ibvs", o, plan.setup.episode, vs::GainTuning{});
    for (int k = 0; k < 6; ++k) o.gains(k) = tuned[k].gain;
  }

  auto ours = vs::make_controller("ibvs", o);
  vs::KinematicPlant plant;
  VispIbvs visp(plan, o.gains);
  const std::size_t n = plan.episodes.size();
  std::vector<Result> a(n), b(n);
  double best_ours = 1e30, best_visp = 1e30;
  long iters_ours = 0, iters_visp = 0;
  // Alternate the two so that both see the same machine load; keep each one's best pass.
  for (int rep = 0; rep < repeat; ++rep) {
    auto t0 = Clock::now();
    iters_ours = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const vs::Episode& ep = plan.episodes[i];
      vs::IdealCamera cam(o.intrinsics, ep.sigma_px);
      const vs::EpisodeResult res = vs::run_episode(ep, plan.setup.episode, *ours, plant, cam, nullptr);
      a[i] = {res.outcome, res.iterations};
      iters_ours += res.iterations + 1;  // measurements, including the final one
    }
    best_ours = std::min(best_ours, std::chrono::duration<double>(Clock::now() - t0).count());
    t0 = Clock::now();
    iters_visp = 0;
    for (std::size_t i = 0; i < n; ++i) {
      b[i] = visp.run(plan.episodes[i]);
      iters_visp += b[i].iterations + 1;
    }
    best_visp = std::min(best_visp, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::size_t same = 0, same_outcome = 0;
  for (std::size_t i = 0; i < n; ++i) {
    same_outcome += a[i].outcome == b[i].outcome;
    same += a[i].outcome == b[i].outcome && a[i].iterations == b[i].iterations;
  }
  const double us_ours = 1e6 * best_ours / iters_ours, us_visp = 1e6 * best_visp / iters_visp;
  std::printf("spec %s: %zu IBVS episodes (trials %d), best of %d passes, 1 thread\n",
              r.spec->name.c_str(), n, trials, repeat);
  std::printf("%-10s %12s %10s %14s %12s\n", "", "iterations", "wall_s", "us/iteration", "episodes/s");
  std::printf("%-10s %12ld %10.4f %14.3f %12.0f\n", "vsbench", iters_ours, best_ours, us_ours, n / best_ours);
  std::printf("%-10s %12ld %10.4f %14.3f %12.0f\n", "ViSP", iters_visp, best_visp, us_visp, n / best_visp);
  std::printf("ViSP / vsbench per iteration: %.2fx\n", us_visp / us_ours);
  std::printf("same outcome: %zu of %zu episodes; same outcome and iteration count: %zu of %zu\n",
              same_outcome, n, same, n);
  return 0;
}
