// The paper's four canonical tasks (section 3.1) as initial camera poses relative to the goal,
// and initial poses beyond them: an explicit list, or poses drawn from a distribution.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "camera/lens.h"
#include "geometry/pose.h"
#include "scene/target.h"

namespace vs {

enum class TaskKind {
  kOpticalAxisRotation,     // magnitude: degrees about the camera's z axis (paper: 30..210)
  kOpticalAxisTranslation,  // magnitude: metres along z, positive = toward the target (-1..1)
  kCameraYRotation,         // magnitude: degrees about the camera's own y axis (10..80)
  kFeatureRotation,         // magnitude: degrees, the target rotated about an in-plane axis
                            // through the centroid of its points, perpendicular to the
                            // optical axis (10..80)
  kPose,                    // magnitude: scale factor applied to an explicit pose's twist
  kPoses,                   // magnitude: index 0..N-1 into a list of explicit poses
  kRandomPose,              // magnitude: index 0..K-1 into K poses drawn from a distribution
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
  // kPoses, kRandomPose: the initial camera poses T_goal_cam, one per magnitude index.
  std::vector<Pose> poses;
};

// A distribution of a magnitude (a distance in metres or an angle in radians): uniform on
// [min, max], or normal with mean and sigma (a negative draw is a draw in the opposite
// direction, which for a uniformly random direction or axis is the same distribution).
struct MagnitudeDistribution {
  enum class Kind { kUniform, kNormal };
  Kind kind = Kind::kUniform;
  double min = 0, max = 0;     // kUniform
  double mean = 0, sigma = 0;  // kNormal
};

// Random initial poses as the servo literature draws them for "large displacements": the
// camera displaced by a translation of uniformly random direction (uniform on the sphere) and
// a magnitude drawn from `translation_m`, and rotated about a uniformly random axis by an angle
// drawn from `rotation_rad`. T_goal_cam = {R(axis, angle), magnitude * direction}.
struct PoseDistribution {
  MagnitudeDistribution translation_m;
  MagnitudeDistribution rotation_rad;
};

struct RandomPoses {
  std::vector<Pose> poses;   // T_goal_cam, in draw order
  std::vector<int> redraws;  // per pose: draws refused by `acceptable` before it
  bool complete = true;      // false: some pose was refused max_redraws times (poses is short)
};

// `count` poses from `d`, drawn in order from one stream seeded by `seed` (PortableRandom: the
// same on every platform; independent of threads and shards, which all draw the same list). A
// draw `acceptable` refuses is drawn again, at most max_redraws times per pose.
// The stream of a spec's random poses: its own, apart from every episode's noise seed.
inline std::uint64_t random_pose_seed(std::uint64_t spec_seed) {
  return spec_seed ^ 0x72616e646f6d5f70ull;  // "random_p"
}

// Every point of the target is in front of the camera at T_goal_cam (z > 0) and its image is
// on the image (Lens::in_field and Lens::on_image: always, on the infinite image plane): a
// start the camera sees, the condition random poses are redrawn on.
bool target_in_view(const Lens& lens, const Points3& P_goal, const Pose& T_goal_cam);
bool target_in_view(const Lens& lens, const TargetPoints& P_goal, const Pose& T_goal_cam);

RandomPoses draw_random_poses(const PoseDistribution& d, int count, std::uint64_t seed,
                              const std::function<bool(const Pose&)>& acceptable,
                              int max_redraws = 1000);

// Initial camera pose T_goal_cam for `task` at `magnitude` (degrees or metres, see TaskKind).
// Rotating the target (kFeatureRotation) is modelled as the equivalent camera motion, so the
// target always stays where Target says.
Pose initial_camera_pose(const Task& task, double magnitude, const Target& target);

}  // namespace vs
