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

const char* const kGainDofNames[6] = {"Tx", "Ty", "Tz", "wx", "wy", "wz"};

const char* gain_found_name(GainFound f) {
  switch (f) {
    case GainFound::kTuned: return "tuned";
    case GainFound::kClosest: return "closest";
    case GainFound::kUntunable: return "untunable";
  }
  return "untunable";
}

namespace {

// One single-DOF episode of the tuning: iterations to converge (-1 if it has not converged
// after `limit` iterations), how it ended and its final mean error. The episode runs the same
// iterations whatever the limit, so an episode cut at `limit` converges exactly when an uncut
// one converges by iteration `limit`.
struct TuningEpisode {
  int iterations = -1;
  Outcome outcome = Outcome::kTimeout;
  double final_error_px = 0;
};

TuningEpisode run_tuning_episode(const ControllerMaker& make, const ControllerOptions& base,
                                 const EpisodeSetup& setup, int j, double g, const Pose& start,
                                 int limit, const std::atomic<bool>* cancel) {
  ControllerOptions o = base;
  o.gains.setZero();
  o.gains(j) = g;  // the other gains zero too, so no DOF is driven by its own error
  std::string why;
  auto inner = make(o, &why);
  // A law that refuses the tuning's gains cannot be tuned: an error, not "did not converge"
  // (which would leave it an arbitrary gain, 0 when it refuses every one).
  if (!inner) {
    char gain[32];
    std::snprintf(gain, sizeof gain, "%g", g);
    throw std::runtime_error("gain tuning: the controller refuses the options of the tuning of " +
                             std::string(kGainDofNames[j]) + " (its gain " + gain +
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
  ep.tuning_dof = j;  // a law from outside the core says so when it fails here
  const EpisodeResult r = run_episode(ep, s, ctrl, plant, camera, nullptr);
  return {r.outcome == Outcome::kConverged ? r.iterations : -1, r.outcome, r.final_error_px};
}

int iterations_for(const ControllerMaker& make, const ControllerOptions& base,
                   const EpisodeSetup& setup, int j, double g, const Pose& start, int limit,
                   const std::atomic<bool>* cancel) {
  return run_tuning_episode(make, base, setup, j, g, start, limit, cancel).iterations;
}

bool cancelled(const GainTuning& tuning) {
  return tuning.cancel && tuning.cancel->load(std::memory_order_relaxed);
}

// No gain converges within the target: the scan again, each episode up to 20 x the target,
// for the gain whose iteration count comes closest to it; with none converging at all, gain 0
// and what the scan saw (TuningTrace).
TunedDof closest_gain(const ControllerMaker& make, const ControllerOptions& base,
                      const EpisodeSetup& setup, const GainTuning& tuning, int j,
                      const Pose& start) {
  const int target = tuning.iterations, limit = 20 * target;
  TunedDof best{0, -1, GainFound::kUntunable, {}};
  TuningTrace& trace = best.trace;
  trace.limit_iterations = limit;
  // The error at the start: an episode that may not command once.
  trace.initial_error_px =
      run_tuning_episode(make, base, setup, j, 1e-3, start, 0, tuning.cancel).final_error_px;
  trace.least_error_px = trace.initial_error_px;
  for (double g = 1e-3; g <= 2.0 && !cancelled(tuning); g *= 1.25) {
    const TuningEpisode e = run_tuning_episode(make, base, setup, j, g, start, limit, tuning.cancel);
    if (trace.gains_tried++ == 0) trace.gain_min = g;
    trace.gain_max = g;
    ++trace.outcomes[static_cast<int>(e.outcome)];
    if (e.final_error_px < trace.least_error_px) {  // NaN (a numerical end) never is
      trace.least_error_px = e.final_error_px;
      trace.least_error_gain = g;
    }
    const int it = e.iterations;
    if (it >= 0 && (best.iterations < 0 || std::abs(it - target) < std::abs(best.iterations - target))) {
      best.gain = g;
      best.iterations = it;
      best.found = GainFound::kClosest;
    }
  }
  if (best.found == GainFound::kClosest) best.trace = TuningTrace{};
  return best;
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
  if (hi_iters < 0) return closest_gain(make, base, setup, tuning, j, start);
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
  return {hi, hi_iters, GainFound::kTuned, {}};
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

namespace vs {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// "30 timeout, 2 numerical": how the scan's episodes ended.
std::string outcome_counts(const TuningTrace& t) {
  std::string out;
  for (int o = 0; o < kNumOutcomes; ++o)
    if (t.outcomes[o])
      out += (out.empty() ? "" : ", ") + std::to_string(t.outcomes[o]) + " " +
             outcome_name(static_cast<Outcome>(o));
  return out.empty() ? "none ran" : out;
}

// What DOF j's search tried and saw, in one sentence.
std::string tried_and_saw(int j, const TuningTrace& t, const GainTuning& tuning, double converged_px) {
  const std::string start = j < 3 ? num(tuning.translation_m) + " m along " + "xyz"[j] + std::string(" alone")
                                  : num(tuning.rotation_deg) + " deg about " + "xyz"[j - 3] + std::string(" alone");
  std::string s = "from a start " + start + " (mean error " + num(t.initial_error_px) + " px), " +
                  std::to_string(t.gains_tried) + " gains " + num(t.gain_min) + ".." +
                  num(t.gain_max) + " each ran up to " + std::to_string(t.limit_iterations) +
                  " iterations and none brought the error below halt.converged_px (" +
                  num(converged_px) + " px): " + outcome_counts(t) + "; the least final error " +
                  num(t.least_error_px) + " px";
  if (t.least_error_gain > 0) s += " (gain " + num(t.least_error_gain) + ")";
  if (!(t.least_error_px < 0.999 * t.initial_error_px))
    s += ", no better than at the start: the law may return no " + std::string(kGainDofNames[j]) +
         " at all";
  return s;
}

}  // namespace

TuningCheck check_tuned_gains(const std::string& entry, const std::array<TunedDof, 6>& tuned,
                              const std::array<bool, 6>& displaced, const GainTuning& tuning,
                              double converged_px) {
  TuningCheck c;
  for (int j = 0; j < 6; ++j) {
    if (tuned[j].found != GainFound::kUntunable) continue;
    const std::string dof = kGainDofNames[j];
    const std::string saw = tried_and_saw(j, tuned[j].trace, tuning, converged_px);
    if (!displaced[j]) {
      c.warnings.push_back("gains: auto cannot tune " + dof + " of controller '" + entry + "' (" +
                           saw + "); the task does not displace " + dof + ", so it keeps gain 0");
      continue;
    }
    std::string example;
    for (int k = 0; k < 6; ++k)
      example += (k ? ", " : "") + (k == j || tuned[k].found == GainFound::kUntunable
                                         ? std::string(kGainDofNames[k]) + "_gain"
                                         : num(tuned[k].gain));
    c.errors.push_back(
        "gains: auto cannot tune " + dof + " of controller '" + entry + "', and the task displaces " +
        dof + ": " + saw + ". With gain 0 the camera would not move in " + dof +
        " and a stall would count as 'steady', a success. Give '" + entry +
        "' explicit gains [Tx, Ty, Tz, wx, wy, wz] that work for it (docs/SPEC.md, `gains`), e.g. "
        "gains: {" + entry + ": [" + example + "]} with the tuned values of the others");
  }
  return c;
}

}  // namespace vs
