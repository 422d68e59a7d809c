#include "scene/task.h"

#include <cmath>

#include "geometry/angles.h"

namespace vs {

const char* task_name(TaskKind k) {
  switch (k) {
    case TaskKind::kOpticalAxisRotation: return "optical_axis_rotation";
    case TaskKind::kOpticalAxisTranslation: return "optical_axis_translation";
    case TaskKind::kCameraYRotation: return "camera_y_rotation";
    case TaskKind::kFeatureRotation: return "feature_rotation";
    case TaskKind::kPose: return "pose";
  }
  return "?";
}

bool parse_task_kind(const std::string& s, TaskKind* out) {
  for (TaskKind k : {TaskKind::kOpticalAxisRotation, TaskKind::kOpticalAxisTranslation,
                     TaskKind::kCameraYRotation, TaskKind::kFeatureRotation, TaskKind::kPose}) {
    if (s == task_name(k)) {
      *out = k;
      return true;
    }
  }
  return false;
}

Pose initial_camera_pose(const Task& task, double magnitude, const Target& target) {
  Pose T;
  switch (task.kind) {
    case TaskKind::kOpticalAxisRotation:
      T.R = rotation(Eigen::Vector3d::UnitZ(), rad_from_deg(magnitude));
      break;
    case TaskKind::kOpticalAxisTranslation:
      T.t = Eigen::Vector3d(0, 0, magnitude);
      break;
    case TaskKind::kCameraYRotation:
      T.R = rotation(Eigen::Vector3d::UnitY(), rad_from_deg(magnitude));
      break;
    case TaskKind::kFeatureRotation: {
      // Target rotated by Rf about its centre c: P' = c + Rf (P - c). The camera pose that
      // sees the unrotated target as the camera at the goal sees P' is T = {Rf^T, c - Rf^T c}.
      const Eigen::Vector3d axis =
          task.feature_axis == 'x' ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      const Eigen::Matrix3d Rf = rotation(axis, rad_from_deg(magnitude));
      const Eigen::Vector3d c(0, 0, target.depth_m);
      T.R = Rf.transpose();
      T.t = c - Rf.transpose() * c;
      break;
    }
    case TaskKind::kPose: {
      const Eigen::Vector3d w = magnitude * task.pose_theta_u_rad;
      T.R = w.norm() > 0 ? rotation(w, w.norm()) : Eigen::Matrix3d::Identity();
      T.t = magnitude * task.pose_translation_m;
      break;
    }
  }
  return T;
}

}  // namespace vs
