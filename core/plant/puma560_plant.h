// The work cell of section 3.5: a PUMA 560 simulated in ODE carrying the camera on its flange.
//
// Frames:
//   base    the robot's DH frame 0 (z up, gravity -z), metres;
//   flange  DH frame 6 (z along the last joint's axis, pointing out of the flange);
//   cam     the camera (x right, y down, z optical axis), T_flange_cam from the config;
//   goal    the camera frame at the goal configuration q_goal: the Plant interface's world.
// T_base_goal = FK(q_goal) * T_flange_cam (true hand-eye), so the goal is reachable by
// construction; the target plane (scene/target.h) lies target.depth_m along the goal optical
// axis, i.e. 0.60 m below the goal camera in the experiment set-up.
//
// One servo iteration = one video frame (frame_period_s). apply(twist):
//   camera twist (per frame) / frame period -> camera velocity
//   -> flange velocity through the BELIEVED hand-eye transform (adjoint)
//   -> joint rates by damped least squares on the DH Jacobian at the measured joint angles
//   -> uniformly scaled down so no joint exceeds its rate limit (the direction is kept)
//   -> velocity set-points of the hinge motors (torque limited), ODE steps through the frame.
// camera() reads the flange body's simulated pose and applies the TRUE hand-eye transform.
//
// Threads: each instance owns its ODE world; instances may live in different threads (one
// per thread at a time). ODE is initialised once per process, per-thread data on first use.
#pragma once

#include <array>
#include <memory>

#include "geometry/angles.h"
#include "plant/plant.h"
#include "plant/puma560_model.h"

namespace vs {

struct Puma560Config {
  double physics_dt_s = 1e-3;         // ODE step (1 kHz)
  double frame_period_s = 1.0 / 30.0; // one servo iteration: one video frame (30 Hz)
  bool gravity = true;                // (0, 0, -9.81) m/s^2 in the base frame

  // Joint torque limits of the velocity motors (dParamFMax), N m at the joint. Assumed values
  // of the order of the PUMA 560's peak joint torques; the reference data has none.
  std::array<double, 6> torque_limit_nm = {100.0, 190.0, 90.0, 25.0, 20.0, 21.0};
  // Joint rate limits, rad/s (assumed, of the order of the PUMA 560's maximum joint speeds).
  std::array<double, 6> rate_limit_rad_s = {2.5, 2.5, 2.5, 5.0, 5.0, 5.0};
  // Reflected motor inertia G^2 Jm added to each link about its joint axis, and motor friction
  // (viscous B, Coulomb Tc, referred to the joint through G), from the reference data.
  bool motor_inertia = true;
  bool friction = true;

  // Damped least squares (Nakamura & Hanafusa / Maciejewski): damping lambda^2 =
  // (1 - (sigma_min/eps)^2) * lambda_max^2 when the smallest singular value of the flange
  // Jacobian sigma_min < eps, else 0 (the exact inverse away from singularities).
  double dls_sigma_threshold = 0.02;   // eps (the Jacobian's translation rows are in m/rad)
  double dls_lambda_max = 0.05;        // lambda_max

  // A joint within this distance of its limit is "at the limit": reset() refuses such initial
  // poses (kUnreachable), apply() ends the episode there (kJointLimit). Radians.
  double joint_limit_margin_rad = 0.01;

  // Hand-eye transform: the camera in the flange frame (true), and the controller's belief of
  // it (equal by default; make them differ to model the paper's coarse calibration). Default:
  // optical axis along the flange z axis, centre 5 cm out and 5 cm off the joint-6 axis, and
  // rotated 130 deg about z so that, with q_goal below, the goal camera's y axis (the default
  // feature_rotation axis) tilts the camera sideways across the arm.
  // The spec writes it as a translation (m) and a rotation theta*u (deg): plant.hand_eye.
  static constexpr std::array<double, 3> kHandEyeTranslationM = {0.0, 0.05, 0.05};
  static constexpr std::array<double, 3> kHandEyeThetaUDeg = {0.0, 0.0, 130.0};
  Pose T_flange_cam = default_hand_eye();
  Pose T_flange_cam_believed = default_hand_eye();

  // The goal configuration (radians): the toolbox's nominal pose qn with the wrist bent the
  // other way (q5 = -45 deg) so that the flange points straight down, and joint 6 at 140 deg.
  // The goal camera then looks straight down from 0.61 m above the base, 0.63 m in front of
  // it. Joint 6 at 140 deg leaves the wrist about 127 deg of positive roll (125 reachable, 130
  // not: the roll also moves joint 1 a little), which reproduces
  // section 4.9's "120 deg was the largest rotation attainable"; the default hand-eye rotation
  // makes 40 deg of feature rotation reachable and 45 deg not (section 4.11). The spec writes
  // it in degrees: plant.goal_joints_deg.
  static constexpr std::array<double, 6> kGoalJointsDeg = {0.0, 45.0, -180.0, 0.0, -45.0, 140.0};
  JointVector q_goal_rad = default_goal();

  // A rigid transform as the spec writes one (translation in m, rotation theta*u in deg). The
  // defaults are converted with it and the spec's values too (sweep/plant_factory.cpp), so a
  // spec that leaves them out builds this very config.
  static Pose pose_of(const std::array<double, 3>& translation_m,
                      const std::array<double, 3>& theta_u_deg) {
    const Eigen::Vector3d w(rad_from_deg(theta_u_deg[0]), rad_from_deg(theta_u_deg[1]),
                            rad_from_deg(theta_u_deg[2]));
    Pose T;
    if (w.norm() > 0) T.R = rotation(w, w.norm());
    T.t = Eigen::Vector3d(translation_m[0], translation_m[1], translation_m[2]);
    return T;
  }
  static Pose default_hand_eye() { return pose_of(kHandEyeTranslationM, kHandEyeThetaUDeg); }
  static JointVector default_goal() {
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = rad_from_deg(kGoalJointsDeg[i]);
    return q;
  }
};

class Puma560Plant final : public Plant {
 public:
  explicit Puma560Plant(const Puma560Config& cfg = {});
  ~Puma560Plant() override;
  Puma560Plant(const Puma560Plant&) = delete;
  Puma560Plant& operator=(const Puma560Plant&) = delete;

  // IK (continuation from q_goal, true hand-eye) to the camera pose T_goal_cam. kUnreachable
  // when IK does not converge (outside the workspace) or the solution is not inside the joint
  // limits by joint_limit_margin_rad. On success the arm is at rest in that configuration.
  StepStatus reset(const Pose& T_goal_cam) override;
  Pose camera() const override;  // T_goal_cam from the simulated flange body
  // kJointLimit when a joint comes within the margin of a limit during the frame (the frame
  // ends there); kNumerical on a non-finite state.
  StepStatus apply(const Twist& twist) override;
  int num_joints() const override { return 6; }
  JointVector joints() const override { return q_; }  // measured, unwrapped, radians

  // Places the arm at rest at q (no IK). kUnreachable outside the limits (with the margin).
  StepStatus set_joints(const JointVector& q_rad);

  const Puma560Config& config() const { return cfg_; }
  const Pose& T_base_goal() const { return T_base_goal_; }
  // Simulated pose of DH frame i (1..6) in the base frame, from ODE body i (tests).
  Pose link_pose_sim(int i) const;
  JointVector joint_rates() const;     // measured hinge rates, rad/s
  JointVector last_command() const { return qd_cmd_; }  // joint rates of the last apply()
  int physics_steps_per_frame() const { return steps_per_frame_; }

 private:
  struct Ode;
  void set_body_poses(const JointVector& q);  // bodies at rest on the DH chain of q
  void place(const JointVector& q);           // ... and the measured state reset to q
  void read_joints();

  Puma560Config cfg_;
  std::unique_ptr<Ode> ode_;
  Pose T_base_goal_;
  Pose T_goal_base_;
  puma560::Matrix6d Ad_believed_;  // adjoint of the believed T_flange_cam
  JointVector lower_, upper_;
  JointVector q_ = JointVector::Zero();       // measured joint angles (unwrapped)
  JointVector q_attach_ = JointVector::Zero();  // where the hinges were zeroed (mid-range)
  JointVector qd_cmd_ = JointVector::Zero();
  int steps_per_frame_ = 33;
};

}  // namespace vs
