// The interaction matrix (image Jacobian) of a point, eq. (6) of the paper, written for
// normalized coordinates x = X/Z, y = Y/Z and the camera twist (v, w) in the camera frame:
//   d/dt [x, y]^T = L(x, y, Z) [v; w].
// The paper's eq. (6) is the same matrix in pixels (times the focal length) with its sign
// convention for the feature velocity; vsbench uses the standard form (Chaumette 1998) with
// the control law v = -Gamma L^+ (s - s*), so that a positive gain always reduces the error.
//
// Stacks for any number of points: the paper's four with fixed-size types (Cols = 4, the types
// below without a suffix), or N up to kMaxTargetPoints at run time (Cols = Eigen::Dynamic,
// storage for the maximum inside the matrix, never on the heap).
#pragma once

#include <Eigen/Core>

#include "camera/features.h"

namespace vs {

using InteractionMatrix = Eigen::Matrix<double, 2, 6>;

// Rows of the stack of Cols points (camera/features.h: kNumPoints or Eigen::Dynamic).
constexpr int stacked_rows_of(int cols) { return cols == Eigen::Dynamic ? Eigen::Dynamic : 2 * cols; }

template <int Cols>
using NormalizedPointsOf = Eigen::Matrix<double, 2, Cols, 0, 2, max_points_of(Cols)>;
template <int Cols>
using StackedInteractionOf =
    Eigen::Matrix<double, stacked_rows_of(Cols), 6, 0, 2 * max_points_of(Cols), 6>;
template <int Cols>
using StackedErrorOf = Eigen::Matrix<double, stacked_rows_of(Cols), 1, 0, 2 * max_points_of(Cols), 1>;

// The paper's four points (these are exactly Eigen::Matrix<double, 8, 6> and <8, 1>).
using StackedInteraction = StackedInteractionOf<kNumPoints>;
using StackedError = StackedErrorOf<kNumPoints>;

// L of one normalized point at depth Z (metres).
inline InteractionMatrix interaction_matrix(double x, double y, double Z) {
  InteractionMatrix L;
  const double iz = 1.0 / Z;
  L << -iz, 0.0, x * iz, x * y, -(1.0 + x * x), y,
       0.0, -iz, y * iz, 1.0 + y * y, -x * y, -x;
  return L;
}

// The 2N x 6 stack for all points: rows 2i, 2i+1 belong to point i. Z: the depth of each
// point (metres), any vector expression of N entries.
template <int Cols, int MaxCols, class DepthVector>
StackedInteractionOf<Cols> stacked_interaction(
    const Eigen::Matrix<double, 2, Cols, 0, 2, MaxCols>& xy, const Eigen::MatrixBase<DepthVector>& Z) {
  static_assert(MaxCols == max_points_of(Cols), "points of the stack's own types");
  StackedInteractionOf<Cols> L(2 * xy.cols(), 6);
  for (int i = 0; i < xy.cols(); ++i)
    L.template block<2, 6>(2 * i, 0) = interaction_matrix(xy(0, i), xy(1, i), Z(i));
  return L;
}

// (s - s*) stacked in the same row order.
template <int Cols, int MaxCols>
StackedErrorOf<Cols> stacked_error(const Eigen::Matrix<double, 2, Cols, 0, 2, MaxCols>& s,
                                   const Eigen::Matrix<double, 2, Cols, 0, 2, MaxCols>& s_goal) {
  static_assert(MaxCols == max_points_of(Cols), "points of the stack's own types");
  const Eigen::Matrix<double, 2, Cols, 0, 2, MaxCols> e = s - s_goal;
  return Eigen::Map<const StackedErrorOf<Cols>>(e.data(), 2 * e.cols());
}

}  // namespace vs
