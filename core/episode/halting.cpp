#include "episode/halting.h"

#include <algorithm>
#include <cmath>

namespace vs {

template <int Cols>
std::optional<Outcome> HaltMonitor::check(int k, const FeaturesOf<Cols>& measured,
                                          const FeaturesOf<Cols>& goal,
                                          const typename NotDeducedDepths<Cols>::type& depth_m,
                                          double camera_distance_m,
                                          const Intrinsics& K) {
  if (k > 0 || rules_.check_initial) {
    if ((depth_m.array() <= 0.0).any()) return Outcome::kDepth;
    if (camera_distance_m > rules_.retreat_m) return Outcome::kRetreat;
    const double radius =
        (measured.colwise() - Eigen::Vector2d(K.u0_px, K.v0_px)).colwise().norm().maxCoeff();
    if (radius > rules_.excursion_px) return Outcome::kExcursion;
  }

  const double err = rules_.converged_on == HaltRules::ErrorNorm::kMean
                         ? mean_error_px(measured, goal)
                         : max_error_px(measured, goal);
  if (err < rules_.converged_px) return Outcome::kConverged;

  // Steady state is judged on the mean error whatever the success norm (3.2 and 3.5 both say
  // "average error").
  const double mean = mean_error_px(measured, goal);
  const int w = std::min(rules_.steady_window, kMaxWindow);
  history_[count_ % (kMaxWindow + 1)] = mean;
  ++count_;
  if (w > 0 && count_ > w) {
    const auto at = [&](int back) { return history_[(count_ - 1 - back) % (kMaxWindow + 1)]; };
    bool steady;
    if (rules_.steady_rule == HaltRules::SteadyRule::kEndpoints) {
      steady = std::abs(at(0) - at(w)) < rules_.steady_px;
    } else {
      double lo = at(0), hi = at(0);
      for (int b = 1; b <= w; ++b) {
        lo = std::min(lo, at(b));
        hi = std::max(hi, at(b));
      }
      steady = hi - lo < rules_.steady_px;
    }
    if (steady) return Outcome::kSteady;
  }

  if (k >= rules_.max_iterations) return Outcome::kTimeout;
  return std::nullopt;
}

template std::optional<Outcome> HaltMonitor::check<kNumPoints>(
    int, const Features&, const Features&, const Depths&, double, const Intrinsics&);
template std::optional<Outcome> HaltMonitor::check<Eigen::Dynamic>(
    int, const FeaturesN&, const FeaturesN&, const DepthsN&, double, const Intrinsics&);

}  // namespace vs
