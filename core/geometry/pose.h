// Rigid transforms and the exponential map of SE(3).
//
// Frame convention: Pose `T_a_b` maps coordinates of a point expressed in frame b into frame a:
//   p_a = T_a_b.R * p_b + T_a_b.t.
// The world frame of every simulation is the goal camera frame ("goal frame"): x right, y down,
// z along the optical axis, metres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace vs {

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();  // metres

  static Pose Identity() { return {}; }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return R * p + t; }
  Pose operator*(const Pose& o) const { return {R * o.R, R * o.t + t}; }
  Pose inverse() const { return {R.transpose(), -R.transpose() * t}; }
};

// Rotation by `angle_rad` about the unit `axis`.
inline Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
}

// Skew-symmetric matrix [w]x with [w]x v = w x v.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

// Axis-angle vector theta*u of R (|theta| in [0, pi]), stable near 0 and near pi (Eigen).
inline Eigen::Vector3d theta_u(const Eigen::Matrix3d& R) {
  Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

// Rotation angle of R in radians, in [0, pi].
inline double rotation_angle(const Eigen::Matrix3d& R) {
  const double c = std::clamp((R.trace() - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(c);
}

// exp of the twist (v, w) in se(3): the rigid motion after moving for unit time with constant
// body velocity v (metres) and w (radians). Closed form (Rodrigues and the left Jacobian),
// with a Taylor series near w = 0.
inline Pose se3_exp(const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  const double th = w.norm();
  const Eigen::Matrix3d W = skew(w);
  const Eigen::Matrix3d W2 = W * W;
  double a, b, c;  // sin(th)/th, (1-cos th)/th^2, (th - sin th)/th^3
  if (th < 1e-6) {
    const double th2 = th * th;
    a = 1.0 - th2 / 6.0;
    b = 0.5 - th2 / 24.0;
    c = 1.0 / 6.0 - th2 / 120.0;
  } else {
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / (th * th);
    c = (th - std::sin(th)) / (th * th * th);
  }
  Pose T;
  T.R = Eigen::Matrix3d::Identity() + a * W + b * W2;
  T.t = (Eigen::Matrix3d::Identity() + b * W + c * W2) * v;
  return T;
}

}  // namespace vs
