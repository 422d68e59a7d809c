#include "episode/outcome.h"

namespace vs {

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kConverged: return "converged";
    case Outcome::kSteady: return "steady";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kRetreat: return "retreat";
    case Outcome::kDepth: return "depth";
    case Outcome::kExcursion: return "excursion";
    case Outcome::kJointLimit: return "joint_limit";
    case Outcome::kFeatureLost: return "feature_lost";
    case Outcome::kUnreachable: return "unreachable";
    case Outcome::kNumerical: return "numerical";
  }
  return "?";
}

bool parse_outcome(const std::string& s, Outcome* out) {
  for (int i = 0; i < kNumOutcomes; ++i)
    if (s == outcome_name(static_cast<Outcome>(i))) {
      *out = static_cast<Outcome>(i);
      return true;
    }
  return false;
}

}  // namespace vs
