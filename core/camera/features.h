// Image features: the pixel coordinates of the target's points, one column per point.
#pragma once

#include <Eigen/Core>

namespace vs {

// The paper's target is the four corners of a square (section 3.4); the hot loop uses
// fixed-size types for it.
constexpr int kNumPoints = 4;
// Targets of their own points have 4 to kMaxTargetPoints (scene/target.h); types sized at run
// time for them keep storage for this many inside the matrix, never on the heap.
constexpr int kMaxTargetPoints = 64;

using Features = Eigen::Matrix<double, 2, kNumPoints>;   // pixels, column i = point i
using Depths = Eigen::Matrix<double, kNumPoints, 1>;     // metres, camera frame z
using Points3 = Eigen::Matrix<double, 3, kNumPoints>;    // metres, one column per point

// Mean over points of the Euclidean distance to the goal features, pixels (section 3.2).
inline double mean_error_px(const Features& s, const Features& s_goal) {
  return (s - s_goal).colwise().norm().mean();
}
// Largest distance of a point to the goal features, pixels (the experiments' rule, 3.5).
inline double max_error_px(const Features& s, const Features& s_goal) {
  return (s - s_goal).colwise().norm().maxCoeff();
}

}  // namespace vs
