// Image features: the pixel coordinates of the target's points, one column per point.
//
// Every point type comes in two column counts Cols: the paper's four points with fixed-size
// types (Cols = kNumPoints; the names without a suffix), and N points at run time (Cols =
// Eigen::Dynamic; the names with N), whose storage for kMaxTargetPoints lies inside the matrix,
// never on the heap. The servo loop and the laws are written once for both (templates on
// Cols): the paper's target keeps the fixed-size arithmetic, digit for digit and at its speed.
#pragma once

#include <Eigen/Core>

namespace vs {

// The paper's target is the four corners of a square (section 3.4).
constexpr int kNumPoints = 4;
// Targets of their own points have 4 to kMaxTargetPoints (scene/target.h).
constexpr int kMaxTargetPoints = 64;

// Column count Cols (kNumPoints or Eigen::Dynamic) and its compile-time maximum.
constexpr int max_points_of(int cols) { return cols == Eigen::Dynamic ? kMaxTargetPoints : cols; }

template <int Cols>
using FeaturesOf = Eigen::Matrix<double, 2, Cols, 0, 2, max_points_of(Cols)>;  // pixels, column i = point i
template <int Cols>
using DepthsOf = Eigen::Matrix<double, Cols, 1, 0, max_points_of(Cols), 1>;    // metres, camera frame z
template <int Cols>
using Points3Of = Eigen::Matrix<double, 3, Cols, 0, 3, max_points_of(Cols)>;   // metres, one column per point

// The paper's four points (exactly Eigen::Matrix<double, 2, 4>, <4, 1> and <3, 4>).
using Features = FeaturesOf<kNumPoints>;
using Depths = DepthsOf<kNumPoints>;
using Points3 = Points3Of<kNumPoints>;
// N points at run time.
using FeaturesN = FeaturesOf<Eigen::Dynamic>;
using DepthsN = DepthsOf<Eigen::Dynamic>;
using Points3N = Points3Of<Eigen::Dynamic>;

// Mean over points of the Euclidean distance to the goal features, pixels (section 3.2).
template <int Cols, int MaxCols>
double mean_error_px(const Eigen::Matrix<double, 2, Cols, 0, 2, MaxCols>& s,
                     const Eigen::Matrix<double, 2, Cols, 0, 2, MaxCols>& s_goal) {
  return (s - s_goal).colwise().norm().mean();
}
// Largest distance of a point to the goal features, pixels (the experiments' rule, 3.5).
template <int Cols, int MaxCols>
double max_error_px(const Eigen::Matrix<double, 2, Cols, 0, 2, MaxCols>& s,
                    const Eigen::Matrix<double, 2, Cols, 0, 2, MaxCols>& s_goal) {
  return (s - s_goal).colwise().norm().maxCoeff();
}

}  // namespace vs
