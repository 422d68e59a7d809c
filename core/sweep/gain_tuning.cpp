#include "sweep/gain_tuning.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "camera/sensor.h"
#include "geometry/angles.h"
#include "plant/kinematic_plant.h"

namespace vs {

namespace {

// Iterations to converge with gain `g` on DOF `j` alone, or -1 if the episode has not converged
// after `limit` iterations. The episode runs the same iterations whatever the limit, so an
// episode cut at `limit` converges exactly when an uncut one converges by iteration `limit`.
int iterations_for(const ControllerMaker& make, const ControllerOptions& base,
                   const EpisodeSetup& setup, int j, double g, const Pose& start, int limit,
                   const std::atomic<bool>* cancel) {
  ControllerOptions o = base;
  o.gains.setZero();
  o.gains(j) = g;  // the other gains zero too, so no DOF is driven by its own error
  std::string why;
  auto inner = make(o, &why);
  // A law that refuses the tuning's gains cannot be tuned: an error, not "did not converge"
  // (which would leave it an arbitrary gain, 0 when it refuses every one).
  if (!inner) {
    static const char* kDof[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
    char gain[32];
    std::snprintf(gain, sizeof gain, "%g", g);
    throw std::runtime_error("gain tuning: the controller refuses the options of the tuning of " +
                             std::string(kDof[j]) + " (its gain " + gain +
                             ", the other five 0): " + (why.empty() ? "no reason given" : why));
  }
  SingleDof ctrl(std::move(inner), j);
  EpisodeSetup s = setup;
  s.cancel = cancel;
  s.halt.max_iterations = limit;
  s.halt.steady_window = 0;  // only success or the limit
  s.halt.converged_on = HaltRules::ErrorNorm::kMean;
  KinematicPlant plant;
  // The tuning simulation sees the believed pinhole camera on the infinite image plane: a
  // single-DOF displacement that leaves a finite image says nothing about that DOF's gain.
  Intrinsics K = o.intrinsics;
  K.width_px = K.height_px = 0;
  IdealCamera camera(K, 0.0);
  Episode ep;
  ep.T_goal_cam_initial = start;
  ep.depth = DepthMode::kTrue;
  const EpisodeResult r = run_episode(ep, s, ctrl, plant, camera, nullptr);
  return r.outcome == Outcome::kConverged ? r.iterations : -1;
}

bool cancelled(const GainTuning& tuning) {
  return tuning.cancel && tuning.cancel->load(std::memory_order_relaxed);
}

// DOF j's search. Gains are scanned geometrically for the first that converges within `target`
// iterations, then bisected between it and the previous one. Iterations fall as the gain grows
// until the loop overshoots; the scan stops at the first success, before that regime. Both
// only ask whether an episode converges within `target`, so their episodes stop there (a gain
// too small for the target would otherwise run to the limit of 20 x target). Only a DOF that no
// gain converges within `target` needs the iteration counts up to the limit: the scan runs
// again with it, for the gain whose count comes closest to the target.
TunedDof tune_dof(const ControllerMaker& make, const ControllerOptions& base,
                  const EpisodeSetup& setup, const GainTuning& tuning, int j) {
  const int target = tuning.iterations;
  const int limit = 20 * target;
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  if (j < 3) v(j) = tuning.translation_m;
  else w(j - 3) = rad_from_deg(tuning.rotation_deg);
  const Pose start{w.norm() > 0 ? rotation(w, w.norm()) : Eigen::Matrix3d::Identity(), v};
  auto iterations_within = [&](double g, int n) {
    return iterations_for(make, base, setup, j, g, start, n, tuning.cancel);
  };

  double lo = 0, hi = 0;
  int hi_iters = -1;
  for (double g = 1e-3; g <= 2.0 && !cancelled(tuning); g *= 1.25) {
    const int it = iterations_within(g, target);
    if (it >= 0) {
      hi = g;
      hi_iters = it;
      break;
    }
    lo = g;
  }
  if (hi_iters < 0) {  // never fast enough: keep the gain closest to the target
    TunedDof best{0, -1};
    for (double g = 1e-3; g <= 2.0 && !cancelled(tuning); g *= 1.25) {
      const int it = iterations_within(g, limit);
      if (it >= 0 && (best.iterations < 0 || std::abs(it - target) < std::abs(best.iterations - target)))
        best = {g, it};
    }
    return best;
  }
  for (int b = 0; b < 30 && hi - lo > 1e-6 * hi && !cancelled(tuning); ++b) {
    const double mid = 0.5 * (lo + hi);
    const int it = iterations_within(mid, target);
    if (it >= 0) {
      hi = mid;
      hi_iters = it;
    } else {
      lo = mid;
    }
  }
  return {hi, hi_iters};
}

}  // namespace

std::vector<std::array<TunedDof, 6>> tune_gains(const std::vector<GainTuningJob>& jobs,
                                                const EpisodeSetup& setup,
                                                const GainTuning& tuning, int threads) {
  std::vector<std::array<TunedDof, 6>> out(jobs.size());
  const std::size_t searches = 6 * jobs.size();  // search s: DOF s % 6 of job s / 6
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    try {
      for (std::size_t s; !failed.load() && !cancelled(tuning) && (s = next.fetch_add(1)) < searches;) {
        const GainTuningJob& job = jobs[s / 6];
        out[s / 6][s % 6] = tune_dof(job.make, job.base, setup, tuning, static_cast<int>(s % 6));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failed.exchange(true)) failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  const int n = std::min<std::size_t>(std::max(threads, 1), std::max<std::size_t>(searches, 1));
  for (int k = 1; k < n; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
  return out;
}

std::array<TunedDof, 6> tune_gains(const ControllerMaker& make, const ControllerOptions& base,
                                   const EpisodeSetup& setup, const GainTuning& tuning) {
  return tune_gains({GainTuningJob{make, base}}, setup, tuning, 1).front();
}

std::array<TunedDof, 6> tune_gains(const std::string& law, const ControllerOptions& base,
                                   const EpisodeSetup& setup, const GainTuning& tuning) {
  const ControllerMaker make = [&law](const ControllerOptions& o, std::string* why) {
    return make_controller(law, o, why);
  };
  return tune_gains(make, base, setup, tuning);
}

}  // namespace vs
