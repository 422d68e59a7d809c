// The paper's four canonical tasks (section 3.1) as initial camera poses relative to the goal.
#pragma once

#include <string>

#include "geometry/pose.h"
#include "scene/target.h"

namespace vs {

enum class TaskKind {
  kOpticalAxisRotation,     // magnitude: degrees about the camera's z axis (paper: 30..210)
  kOpticalAxisTranslation,  // magnitude: metres along z, positive = toward the target (-1..1)
  kCameraYRotation,         // magnitude: degrees about the camera's own y axis (10..80)
  kFeatureRotation,         // magnitude: degrees, the target rotated about an in-plane axis
                            // through its centre perpendicular to the optical axis (10..80)
  kPose,                    // magnitude: scale factor applied to an explicit pose's twist
};

const char* task_name(TaskKind k);
bool parse_task_kind(const std::string& s, TaskKind* out);

struct Task {
  TaskKind kind = TaskKind::kOpticalAxisRotation;
  // kFeatureRotation: the in-plane axis, 'x' or 'y' of the goal frame.
  char feature_axis = 'y';
  // kPose: the initial camera pose in the goal frame, as translation (m) and theta*u (rad);
  // the magnitude m scales each separately: R = rot(m theta u), t = m t -- 1 is the pose
  // itself. (Not exp(m log T), whose translation would bend with the rotation: the scaled
  // poses' camera centres lie on the straight line from the goal, as SPEC.md promises.)
  Eigen::Vector3d pose_translation_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d pose_theta_u_rad = Eigen::Vector3d::Zero();
};

// Initial camera pose T_goal_cam for `task` at `magnitude` (degrees or metres, see TaskKind).
// Rotating the target (kFeatureRotation) is modelled as the equivalent camera motion, so the
// target always stays where Target says.
Pose initial_camera_pose(const Task& task, double magnitude, const Target& target);

}  // namespace vs
