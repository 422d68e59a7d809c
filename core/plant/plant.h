// The plant: what carries the camera and moves it by the commanded twist.
#pragma once

#include <Eigen/Core>
#include <atomic>

#include "geometry/pose.h"
#include "geometry/twist.h"

namespace vs {

enum class StepStatus {
  kOk,
  kJointLimit,   // the arm reached a joint limit (ends the episode: joint_limit)
  kUnreachable,  // reset(): the initial pose is outside the arm's workspace or joint limits
  kNumerical,    // non-finite state
};

constexpr int kMaxJoints = 6;
using JointVector = Eigen::Matrix<double, kMaxJoints, 1>;  // radians

class Plant {
 public:
  virtual ~Plant() = default;
  // Places the camera at T_goal_cam (camera pose in the goal frame). kUnreachable if it cannot.
  virtual StepStatus reset(const Pose& T_goal_cam) = 0;
  // The true camera pose in the goal frame (read from the simulation, not the command).
  virtual Pose camera() const = 0;
  // Moves by one servo iteration of `twist` (camera frame, per iteration).
  virtual StepStatus apply(const Twist& twist) = 0;
  // Joint angles, for arms; 0 joints for the kinematic camera.
  virtual int num_joints() const { return 0; }
  virtual JointVector joints() const { return JointVector::Zero(); }

  // An interrupt flag (null: none) that apply() checks between physics steps: once it is set,
  // apply() returns at once, the frame cut short and the state meaningless (the episode is
  // discarded). A frame of the arm may hold 100,000 steps, seconds of computing.
  void set_cancel(const std::atomic<bool>* cancel) { cancel_ = cancel; }

 protected:
  bool cancelled() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }

 private:
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace vs
