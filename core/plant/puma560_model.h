// Kinematics of the PUMA 560 from its standard DH table (plant/puma560_reference.h): forward
// kinematics, the manipulator Jacobian, and numerical inverse kinematics.
//
// Frames: the base frame (z up, the toolbox's frame 0) and the DH link frames 1..6; frame 6 is
// the flange (the toolbox's tool transform is identity). Poses are T_base_X (pose.h
// convention: p_base = T * p_X), metres and radians.
#pragma once

#include <array>

#include <Eigen/Core>

#include "geometry/pose.h"
#include "plant/plant.h"

namespace vs::puma560 {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// A_i(q) = Rz(q + offset) Tz(d) Tx(a) Rx(alpha): frame i in frame i-1, link index i in 0..5.
Pose link_transform(int i, double q_rad);

// Frames 0..6 in the base frame: T[0] = identity, T[i] = A_1 ... A_i.
std::array<Pose, 7> link_frames(const JointVector& q_rad);

// T_base_flange (frame 6).
Pose forward_kinematics(const JointVector& q_rad);

// Geometric Jacobian of the flange, rows (v; w), columns joints 1..6, such that the flange's
// spatial velocity is J q_dot. In the base frame: v = velocity of the flange origin, w = angular
// velocity, both in base coordinates (column i = [z_{i-1} x (p_6 - p_{i-1}); z_{i-1}]).
Matrix6d jacobian_base(const JointVector& q_rad);
// The same motion as a body twist of the flange (both halves in flange coordinates):
// J_flange = blockdiag(R^T, R^T) J_base with R = R_base_flange.
Matrix6d jacobian_flange(const JointVector& q_rad);

// Joint limits of the reference data.
JointVector joint_lower_rad();
JointVector joint_upper_rad();

// Adjoint of T_a_b acting on body twists (v; w): a twist of frame b, in b coordinates, as the
// twist of frame a (rigidly attached to b) in a coordinates:
//   w_a = R w_b,  v_a = R v_b + t x (R w_b).
Matrix6d adjoint(const Pose& T_a_b);

struct IkOptions {
  int max_iterations_per_segment = 50;  // Newton-DLS iterations per continuation segment
  double segment_rotation_rad = 0.17;   // continuation: at most ~10 deg of rotation ...
  double segment_translation_m = 0.02;  // ... and 2 cm of translation per segment
  double tolerance_m = 1e-9;            // final position residual
  double tolerance_rad = 1e-9;          // final orientation residual
  double damping = 1e-3;                // constant DLS damping of the Newton steps
};

struct IkResult {
  bool converged = false;
  JointVector q_rad = JointVector::Zero();
  double residual_m = 0;    // |p - p_des|
  double residual_rad = 0;  // rotation angle of R^T R_des (via theta_u)
};

// Numerical IK for T_base_flange_des, by continuation from q_start: the target pose moves from
// FK(q_start) to the desired pose along the SE(3) geodesic in short segments, each solved by
// damped Newton steps from the previous solution. The result therefore lies on the solution
// branch connected to q_start (the arm's configuration at the goal), as a robot driven there
// continuously would be. Joint limits are not checked here (the plant does that).
IkResult inverse_kinematics(const Pose& T_base_flange_des, const JointVector& q_start,
                            const IkOptions& opt = {});

}  // namespace vs::puma560
