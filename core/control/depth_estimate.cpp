#include "control/depth_estimate.h"

namespace vs {

const char* depth_name(DepthMode m) {
  switch (m) {
    case DepthMode::kTrue: return "true";
    case DepthMode::kGoal: return "goal";
    case DepthMode::kInitial: return "initial";
  }
  return "?";
}

bool parse_depth_mode(const std::string& s, DepthMode* out) {
  for (DepthMode m : {DepthMode::kTrue, DepthMode::kGoal, DepthMode::kInitial})
    if (s == depth_name(m)) {
      *out = m;
      return true;
    }
  return false;
}

}  // namespace vs
