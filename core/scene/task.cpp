#include "scene/task.h"

#include <cmath>

#include "geometry/angles.h"
#include "geometry/portable_random.h"

namespace vs {

const char* task_name(TaskKind k) {
  switch (k) {
    case TaskKind::kOpticalAxisRotation: return "optical_axis_rotation";
    case TaskKind::kOpticalAxisTranslation: return "optical_axis_translation";
    case TaskKind::kCameraYRotation: return "camera_y_rotation";
    case TaskKind::kFeatureRotation: return "feature_rotation";
    case TaskKind::kPose: return "pose";
    case TaskKind::kPoses: return "poses";
    case TaskKind::kRandomPose: return "random_pose";
  }
  return "?";
}

bool parse_task_kind(const std::string& s, TaskKind* out) {
  for (TaskKind k : {TaskKind::kOpticalAxisRotation, TaskKind::kOpticalAxisTranslation,
                     TaskKind::kCameraYRotation, TaskKind::kFeatureRotation, TaskKind::kPose,
                     TaskKind::kPoses, TaskKind::kRandomPose}) {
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
      // The centre is the centroid of the points: the axis then lies in the feature point
      // plane, as Task 4 of section 3.1 has it ("an axis perpendicular to the optical axis and
      // lying in the feature point plane"), for a target off the optical axis or off the
      // target frame's z = 0 too. The paper's square: its centre (0, 0, depth_m), exactly.
      const Eigen::Vector3d axis =
          task.feature_axis == 'x' ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      const Eigen::Matrix3d Rf = rotation(axis, rad_from_deg(magnitude));
      Eigen::Vector3d c(0, 0, target.depth_m);
      if (target.points_target_m.cols() > 0) c += target.points_target_m.rowwise().mean();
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
    case TaskKind::kPoses:
    case TaskKind::kRandomPose: {
      const long i = std::lround(magnitude);
      if (i >= 0 && i < static_cast<long>(task.poses.size())) T = task.poses[i];
      break;
    }
  }
  return T;
}

namespace {

double draw(const MagnitudeDistribution& d, PortableRandom& rng) {
  if (d.kind == MagnitudeDistribution::Kind::kNormal) return d.mean + d.sigma * rng.normal();
  return d.min + (d.max - d.min) * rng.uniform();
}

// Uniform on the unit sphere: a normalized standard normal 3-vector.
Eigen::Vector3d direction(PortableRandom& rng) {
  for (;;) {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v(i) = rng.normal();
    const double n = v.norm();
    if (n > 1e-12) return v / n;
  }
}

}  // namespace

namespace {

template <int Cols, int MaxCols>
bool all_in_view(const Lens& lens, const Eigen::Matrix<double, 3, Cols, 0, 3, MaxCols>& P_goal,
                 const Pose& T_goal_cam) {
  const Eigen::Matrix<double, 3, Cols, 0, 3, MaxCols> P = points_in_camera(P_goal, T_goal_cam);
  if (!(P.row(2).array() > 0.0).all()) return false;
  Eigen::Matrix<double, 2, Cols, 0, 2, MaxCols> image(2, P.cols());
  lens.image_px(P, image);
  for (int i = 0; i < P.cols(); ++i)
    if (!lens.in_field(P.col(i)) || !lens.on_image(image.col(i))) return false;
  return true;
}

}  // namespace

bool target_in_view(const Lens& lens, const Points3& P_goal, const Pose& T_goal_cam) {
  return all_in_view(lens, P_goal, T_goal_cam);
}
bool target_in_view(const Lens& lens, const TargetPoints& P_goal, const Pose& T_goal_cam) {
  return all_in_view(lens, P_goal, T_goal_cam);
}

RandomPoses draw_random_poses(const PoseDistribution& d, int count, std::uint64_t seed,
                              const std::function<bool(const Pose&)>& acceptable,
                              int max_redraws) {
  RandomPoses out;
  PortableRandom rng(seed);
  for (int i = 0; i < count; ++i) {
    int refused = 0;
    for (;;) {
      Pose T;
      const Eigen::Vector3d dir = direction(rng);
      T.t = draw(d.translation_m, rng) * dir;
      const Eigen::Vector3d axis = direction(rng);
      T.R = rotation(axis, draw(d.rotation_rad, rng));
      if (acceptable(T)) {
        out.poses.push_back(T);
        out.redraws.push_back(refused);
        break;
      }
      if (++refused > max_redraws) {
        out.complete = false;
        return out;
      }
    }
  }
  return out;
}

}  // namespace vs
