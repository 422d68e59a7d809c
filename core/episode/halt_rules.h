// The halting rules of section 3.2 (simulations) and 3.5 (experiments), every threshold a
// parameter. Defaults are the simulation rules.
#pragma once

namespace vs {

struct HaltRules {
  // Success: the error is below converged_px. "mean" = mean point error (3.2), "max" = every
  // point within the threshold (3.5).
  enum class ErrorNorm { kMean, kMax };
  ErrorNorm converged_on = ErrorNorm::kMean;
  double converged_px = 1.0;

  // Steady state: the mean error varied less than steady_px over the last steady_window
  // iterations (3.2: 0.1 px over 5; 3.5: 0.5 px over 10). The paper leaves open what "varied"
  // means. kRange (default): max - min of e_{k-w..k} < steady_px, which never stops on an
  // error that rises then falls back. kEndpoints: |e_k - e_{k-w}| < steady_px, the literal
  // reading.
  enum class SteadyRule { kRange, kEndpoints };
  SteadyRule steady_rule = SteadyRule::kRange;
  double steady_px = 0.1;
  int steady_window = 5;

  int max_iterations = 300;     // timeout
  double retreat_m = 10.0;      // camera distance from the goal
  double excursion_px = 3000.0; // feature distance from the principal point
  // Whether the failure rules (retreat, depth, excursion) also apply to the initial pose.
  // Default false: task 3 at 80 deg starts with the target centre 4424 px and its farthest
  // feature 7549 px from the principal point (4056 px at 75 deg), and the paper reports those
  // episodes as servoed (Fig. 14), so it cannot have applied the rule before moving.
  bool check_initial = false;
};

}  // namespace vs
