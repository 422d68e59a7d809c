#include "control/depth_estimate.h"

namespace vs {

const char* depth_name(DepthMode m) {
  switch (m) {
    case DepthMode::kTrue: return "true_depth";
    case DepthMode::kGoal: return "goal_depth";
    case DepthMode::kInitial: return "initial_depth";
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

DepthEstimate::DepthEstimate(DepthMode mode, const DepthsN& z_goal_m, double d_goal_m,
                             const DepthsN& z_initial_m, double d_initial_m)
    : mode_(mode), z_goal_m_(z_goal_m), z_initial_m_(z_initial_m), d_goal_m_(d_goal_m),
      d_initial_m_(d_initial_m) {}

DepthsN DepthEstimate::z_hat_m(const DepthsN& z_cam_m) const {
  switch (mode_) {
    case DepthMode::kTrue: return z_cam_m;
    case DepthMode::kGoal: return z_goal_m_;
    case DepthMode::kInitial: return z_initial_m_;
  }
  return z_cam_m;
}

}  // namespace vs
