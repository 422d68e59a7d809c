// How an episode ends. The words are part of the results contract (docs/ARCHITECTURE.md).
#pragma once

#include <string>

namespace vs {

enum class Outcome {
  kConverged,    // mean (sim) or every (experiment) point error below threshold: success
  kSteady,       // the error stopped changing: success, as in the paper
  kTimeout,      // iteration limit reached
  kRetreat,      // camera farther than halt.retreat_m from the goal
  kDepth,        // a point at depth <= 0 (the camera went through the plane)
  kExcursion,    // a feature farther than halt.excursion_px from the principal point
  kJointLimit,   // the arm reached a joint limit
  kFeatureLost,  // a feature left the finite image or could not be found
  kUnreachable,  // the arm cannot reach the initial pose
  kNumerical,    // degenerate or non-finite numbers (singular homography, NaN)
};
constexpr int kNumOutcomes = 10;

const char* outcome_name(Outcome o);
bool parse_outcome(const std::string& s, Outcome* out);
inline bool is_success(Outcome o) { return o == Outcome::kConverged || o == Outcome::kSteady; }

}  // namespace vs
