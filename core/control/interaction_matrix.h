// The interaction matrix (image Jacobian) of a point, eq. (6) of the paper, written for
// normalized coordinates x = X/Z, y = Y/Z and the camera twist (v, w) in the camera frame:
//   d/dt [x, y]^T = L(x, y, Z) [v; w].
// The paper's eq. (6) is the same matrix in pixels (times the focal length) with its sign
// convention for the feature velocity; vsbench uses the standard form (Chaumette 1998) with
// the control law v = -Gamma L^+ (s - s*), so that a positive gain always reduces the error.
#pragma once

#include <Eigen/Core>

#include "camera/features.h"

namespace vs {

using InteractionMatrix = Eigen::Matrix<double, 2, 6>;
using StackedInteraction = Eigen::Matrix<double, 2 * kNumPoints, 6>;
using StackedError = Eigen::Matrix<double, 2 * kNumPoints, 1>;

// L of one normalized point at depth Z (metres).
inline InteractionMatrix interaction_matrix(double x, double y, double Z) {
  InteractionMatrix L;
  const double iz = 1.0 / Z;
  L << -iz, 0.0, x * iz, x * y, -(1.0 + x * x), y,
       0.0, -iz, y * iz, 1.0 + y * y, -x * y, -x;
  return L;
}

// The 8x6 stack for all points: rows 2i, 2i+1 belong to point i.
inline StackedInteraction stacked_interaction(const Eigen::Matrix<double, 2, kNumPoints>& xy,
                                              const Depths& Z) {
  StackedInteraction L;
  for (int i = 0; i < kNumPoints; ++i)
    L.block<2, 6>(2 * i, 0) = interaction_matrix(xy(0, i), xy(1, i), Z(i));
  return L;
}

// (s - s*) stacked in the same row order.
inline StackedError stacked_error(const Eigen::Matrix<double, 2, kNumPoints>& s,
                                  const Eigen::Matrix<double, 2, kNumPoints>& s_goal) {
  Eigen::Matrix<double, 2, kNumPoints> e = s - s_goal;
  return Eigen::Map<const StackedError>(e.data());
}

}  // namespace vs
