// Depth estimates (section 3.3): what the controller is told about the depth of each point
// (IBVS, PC&SH: the Z of each interaction matrix) and about the plane distance d^ (HVS, KD,
// 2.5D, which scale the homography's t/d by it).
#pragma once

#include <string>

namespace vs {

enum class DepthMode {
  kTrue,     // current depth of each point; d^ = current distance of the camera to the plane
  kGoal,     // constant goal depth Z* of each point; d^ = d* (goal camera to plane)
  kInitial,  // constant depth of each point at the initial pose; d^ = initial plane distance
};

const char* depth_name(DepthMode m);
bool parse_depth_mode(const std::string& s, DepthMode* out);

}  // namespace vs
