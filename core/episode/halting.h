// Evaluates the halting rules (section 3.2 / 3.5) iteration by iteration.
#pragma once

#include <array>
#include <optional>

#include "camera/features.h"
#include "camera/pinhole.h"
#include "episode/halt_rules.h"
#include "episode/outcome.h"

namespace vs {

// The depths' type follows the features' (an expression converts to it).
template <int Cols>
struct NotDeducedDepths { using type = DepthsOf<Cols>; };

class HaltMonitor {
 public:
  explicit HaltMonitor(const HaltRules& rules) : rules_(rules) {}

  // Called once per iteration k (0 = initial pose) with the measured features, the true depth
  // of each point (m) and the camera's distance from the goal (m). Returns the outcome if the
  // episode ends here. Order: failures, then success, then steady state, then timeout.
  // Any number of points (Cols of camera/features.h; instantiated for 4 and N).
  template <int Cols>
  std::optional<Outcome> check(int k, const FeaturesOf<Cols>& measured,
                               const FeaturesOf<Cols>& goal,
                               const typename NotDeducedDepths<Cols>::type& depth_m,
                               double camera_distance_m, const Intrinsics& K);

 private:
  static constexpr int kMaxWindow = 64;
  HaltRules rules_;
  std::array<double, kMaxWindow + 1> history_{};  // ring buffer of mean errors
  int count_ = 0;
};

}  // namespace vs
