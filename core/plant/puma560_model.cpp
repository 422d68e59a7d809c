#include "plant/puma560_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "plant/puma560_reference.h"

namespace vs::puma560 {

Pose link_transform(int i, double q_rad) {
  const puma560_ref::Link& L = puma560_ref::kLinks[i];
  const double th = q_rad + L.offset_rad;
  const double ct = std::cos(th), st = std::sin(th);
  const double ca = std::cos(L.alpha_rad), sa = std::sin(L.alpha_rad);
  Pose A;
  // Rz(th) Tz(d) Tx(a) Rx(alpha), multiplied out (standard DH).
  A.R << ct, -st * ca, st * sa,
         st, ct * ca, -ct * sa,
         0, sa, ca;
  A.t << L.a_m * ct, L.a_m * st, L.d_m;
  return A;
}

std::array<Pose, 7> link_frames(const JointVector& q_rad) {
  std::array<Pose, 7> T;
  for (int i = 0; i < 6; ++i) T[i + 1] = T[i] * link_transform(i, q_rad[i]);
  return T;
}

Pose forward_kinematics(const JointVector& q_rad) { return link_frames(q_rad)[6]; }

Matrix6d jacobian_base(const JointVector& q_rad) {
  const std::array<Pose, 7> T = link_frames(q_rad);
  const Eigen::Vector3d p6 = T[6].t;
  Matrix6d J;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d z = T[i].R.col(2);  // joint i+1 turns about z_{i}
    J.block<3, 1>(0, i) = z.cross(p6 - T[i].t);
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

Matrix6d jacobian_flange(const JointVector& q_rad) {
  const Eigen::Matrix3d Rt = forward_kinematics(q_rad).R.transpose();
  Matrix6d J = jacobian_base(q_rad);
  J.topRows<3>() = Rt * J.topRows<3>();
  J.bottomRows<3>() = Rt * J.bottomRows<3>();
  return J;
}

JointVector joint_lower_rad() {
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = puma560_ref::kLinks[i].qlim_rad[0];
  return q;
}
JointVector joint_upper_rad() {
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = puma560_ref::kLinks[i].qlim_rad[1];
  return q;
}

Matrix6d adjoint(const Pose& T) {
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>() = T.R;
  A.topRightCorner<3, 3>() = skew(T.t) * T.R;
  A.bottomRightCorner<3, 3>() = T.R;
  return A;
}

namespace {

// Body-frame pose error of T relative to T_des: (R^T (p_des - p); theta_u(R^T R_des)). Its zero
// is the exact solution; to first order J_flange dq = error.
Vector6d pose_error(const Pose& T, const Pose& T_des) {
  Vector6d e;
  e.head<3>() = T.R.transpose() * (T_des.t - T.t);
  e.tail<3>() = theta_u(T.R.transpose() * T_des.R);
  return e;
}

// Pose a fraction s in [0, 1] of the way from A to B along the geodesic (rotation about the
// relative axis, straight line for the position).
Pose interpolate(const Pose& A, const Pose& B, double s) {
  const Eigen::Vector3d w = theta_u(A.R.transpose() * B.R);
  Pose P;
  P.R = A.R * (w.norm() > 0 ? rotation(w, s * w.norm()) : Eigen::Matrix3d::Identity());
  P.t = A.t + s * (B.t - A.t);
  return P;
}

}  // namespace

IkResult inverse_kinematics(const Pose& T_des, const JointVector& q_start, const IkOptions& opt) {
  IkResult res;
  JointVector q = q_start;
  const Pose T0 = forward_kinematics(q);
  const double rot = rotation_angle(T0.R.transpose() * T_des.R);
  const double dist = (T_des.t - T0.t).norm();
  const int segments = std::max(1, static_cast<int>(std::ceil(std::max(
                                       rot / opt.segment_rotation_rad,
                                       dist / opt.segment_translation_m))));
  const double lambda2 = opt.damping * opt.damping;
  for (int s = 1; s <= segments; ++s) {
    const Pose Ts = interpolate(T0, T_des, static_cast<double>(s) / segments);
    for (int it = 0; it < opt.max_iterations_per_segment; ++it) {
      const Vector6d e = pose_error(forward_kinematics(q), Ts);
      if (!e.allFinite()) return res;
      if (e.head<3>().norm() < opt.tolerance_m && e.tail<3>().norm() < opt.tolerance_rad) break;
      const Matrix6d J = jacobian_flange(q);
      // Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e.
      const Matrix6d A = J * J.transpose() + lambda2 * Matrix6d::Identity();
      q += J.transpose() * A.ldlt().solve(e);
    }
  }
  const Pose T = forward_kinematics(q);
  res.q_rad = q;
  res.residual_m = (T.t - T_des.t).norm();
  // theta_u, not acos((tr R - 1)/2): the latter resolves only ~1e-8 rad near the identity.
  res.residual_rad = theta_u(T.R.transpose() * T_des.R).norm();
  res.converged = q.allFinite() && res.residual_m <= opt.tolerance_m &&
                  res.residual_rad <= opt.tolerance_rad;
  return res;
}

}  // namespace vs::puma560
