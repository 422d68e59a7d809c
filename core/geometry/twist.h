// A camera velocity screw (twist): what a controller commands and a plant executes in one servo iteration.
#pragma once

#include <Eigen/Core>

namespace vs {

// Camera frame. v in metres per iteration, w in radians per iteration (axis-angle rate):
// the plant moves the camera by exp([v, w]) each iteration.
struct Twist {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();

  using Vector6d = Eigen::Matrix<double, 6, 1>;
  Vector6d stacked() const { return (Vector6d() << v, w).finished(); }
  static Twist from(const Vector6d& x) { return {x.head<3>(), x.tail<3>()}; }
  bool finite() const { return v.allFinite() && w.allFinite(); }
};

}  // namespace vs
