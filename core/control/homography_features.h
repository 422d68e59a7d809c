// Helpers shared by the laws: normalizing measured pixels with the controller's own
// intrinsics, and for the homography-based laws (hvs, 2.5d, kd) building the homography
// tracker from the options and the per-iteration measurement of H and its decomposition. Every
// piece takes the column count Cols of camera/features.h (the paper's 4 points, or N).
#pragma once

#include <Eigen/Core>

#include "camera/features.h"
#include "camera/pinhole.h"
#include "control/controller.h"
#include "control/interaction_matrix.h"
#include "homography/tracker.h"

namespace vs {

using NormalizedPoints = NormalizedPointsOf<kNumPoints>;  // (X/Z, Y/Z) per point

// The first px.cols() points of px (pixels) in normalized coordinates, in the types of Cols
// points.
template <int Cols>
NormalizedPointsOf<Cols> normalize_points(const Intrinsics& K, const FeaturesN& px) {
  const int n = static_cast<int>(px.cols());
  NormalizedPointsOf<Cols> xy(2, n);
  for (int i = 0; i < n; ++i) xy.col(i) = K.normalize(px.col(i));
  return xy;
}

// False if o.homography, o.first_normal or o.homography_solver is not a known name (the spec validation refuses
// those before a controller is built; a factory given them returns nullptr).
inline bool make_homography_tracker(const ControllerOptions& o, HomographyTracker* out) {
  HomographyMethod m;
  FirstNormal f;
  HomographySolver s;
  if (!parse_homography_method(o.homography, &m) || !parse_first_normal(o.first_normal, &f) ||
      !parse_homography_solver(o.homography_solver, &s))
    return false;
  *out = HomographyTracker(m, f, s);
  return true;
}

// What hvs, 2.5d and kd share: the goal points in normalized coordinates (and their part of the
// DLT, fixed for the episode), the homography tracker (the previous iteration's normal, for the
// decomposition's choice), and per iteration the measured points, H (goal -> current, eq. 1,
// from all N points) and the selected motion {R, t/d, n} (eq. 2).
template <int Cols>
class PlanarLaw {
 public:
  PlanarLaw(const ControllerOptions& o, const HomographyTracker& tracker)
      : gains_(o.gains), K_(o.intrinsics), tracker_(tracker) {}

  void reset(const Goal& goal) {
    xy_goal_ = normalize_points<Cols>(K_, goal.px);
    goal_homography_ = prepare_homography_goal(xy_goal_);
    tracker_.reset(goal.normal_goal);
  }

 protected:
  // False when there is no usable plane-distance estimate or homography (degenerate points,
  // no visible decomposition): the law then answers CommandStatus::kNumerical.
  bool measure(const Observation& obs, NormalizedPointsOf<Cols>* xy, Eigen::Matrix3d* H,
               PlanarMotion* motion) {
    *xy = normalize_points<Cols>(K_, obs.px);
    return obs.d_hat_m > 0 &&
           tracker_.update(goal_homography_, xy_goal_, *xy, H, motion) == HomographyStatus::kOk;
  }

  Gains gains_;
  Intrinsics K_;
  HomographyTracker tracker_;
  NormalizedPointsOf<Cols> xy_goal_;
  HomographyGoal goal_homography_;  // xy_goal_'s share of the DLT, prepared once per goal
};

}  // namespace vs
