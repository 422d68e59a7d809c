#include "sweep/gain_tuning.h"

#include <cmath>

#include "camera/sensor.h"
#include "plant/kinematic_plant.h"

namespace vs {

namespace {

// Passes on only DOF j of the wrapped controller's twist: "motion in the remaining degrees of
// freedom was held at zero" (3.4). Zeroing the other gains is not enough for the partitioned
// laws, whose coupling terms (e.g. 2.5D's translation compensating the rotation's image motion,
// eq. 11) move other DOFs whatever their gains.
class SingleDof final : public Controller {
 public:
  SingleDof(std::unique_ptr<Controller> inner, int dof) : inner_(std::move(inner)), dof_(dof) {}
  void reset(const Goal& g) override { inner_->reset(g); }
  CommandStatus command(const Observation& obs, const Goal& g, Twist* out) override {
    const CommandStatus st = inner_->command(obs, g, out);
    Twist::Vector6d x = out->stacked();
    for (int k = 0; k < 6; ++k)
      if (k != dof_) x(k) = 0;
    *out = Twist::from(x);
    return st;
  }

 private:
  std::unique_ptr<Controller> inner_;
  int dof_;
};

// Iterations to converge with gain `g` on DOF `j` alone, or -1.
int iterations_for(const ControllerMaker& make, const ControllerOptions& base,
                   const EpisodeSetup& setup, int j, double g, const Pose& start, int limit,
                   const std::atomic<bool>* cancel) {
  ControllerOptions o = base;
  o.gains.setZero();
  o.gains(j) = g;  // the other gains zero too, so no DOF is driven by its own error
  auto inner = make(o, nullptr);
  if (!inner) return -1;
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

}  // namespace

std::array<TunedDof, 6> tune_gains(const ControllerMaker& controller, const ControllerOptions& base,
                                   const EpisodeSetup& setup, const GainTuning& tuning) {
  std::array<TunedDof, 6> out{};
  const int target = tuning.iterations;
  const int limit = 20 * target;
  auto cancelled = [&] { return tuning.cancel && tuning.cancel->load(std::memory_order_relaxed); };
  for (int j = 0; j < 6 && !cancelled(); ++j) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    if (j < 3) v(j) = tuning.translation_m;
    else w(j - 3) = tuning.rotation_deg * M_PI / 180.0;
    const Pose start{w.norm() > 0 ? rotation(w, w.norm()) : Eigen::Matrix3d::Identity(), v};

    // Scan gains geometrically for the first that converges within `target` iterations, then
    // bisect between it and the previous one. Iterations fall as the gain grows until the loop
    // overshoots; the scan stops at the first success, before that regime.
    double lo = 0, hi = 0;
    int hi_iters = -1;
    double best_any = 0;
    int best_any_iters = -1;
    for (double g = 1e-3; g <= 2.0 && !cancelled(); g *= 1.25) {
      const int it = iterations_for(controller, base, setup, j, g, start, limit, tuning.cancel);
      if (it >= 0 && (best_any_iters < 0 || std::abs(it - target) < std::abs(best_any_iters - target))) {
        best_any = g;
        best_any_iters = it;
      }
      if (it >= 0 && it <= target) {
        hi = g;
        hi_iters = it;
        break;
      }
      lo = g;
    }
    if (hi_iters < 0) {  // never fast enough: keep the gain closest to the target
      out[j] = {best_any, best_any_iters};
      continue;
    }
    for (int b = 0; b < 30 && hi - lo > 1e-6 * hi && !cancelled(); ++b) {
      const double mid = 0.5 * (lo + hi);
      const int it = iterations_for(controller, base, setup, j, mid, start, limit, tuning.cancel);
      if (it >= 0 && it <= target) {
        hi = mid;
        hi_iters = it;
      } else {
        lo = mid;
      }
    }
    out[j] = {hi, hi_iters};
  }
  return out;
}

std::array<TunedDof, 6> tune_gains(const std::string& law, const ControllerOptions& base,
                                   const EpisodeSetup& setup, const GainTuning& tuning) {
  const ControllerMaker make = [&law](const ControllerOptions& o, std::string* why) {
    return make_controller(law, o, why);
  };
  return tune_gains(make, base, setup, tuning);
}

}  // namespace vs
