// Helpers shared by the homography-based controllers (hvs, 2.5d, kd): normalizing measured
// pixels with the controller's own intrinsics, and building the homography tracker from the
// options.
#pragma once

#include <Eigen/Core>

#include "camera/features.h"
#include "camera/pinhole.h"
#include "control/controller.h"
#include "homography/tracker.h"

namespace vs {

using NormalizedPoints = Eigen::Matrix<double, 2, kNumPoints>;  // (X/Z, Y/Z) per point

inline NormalizedPoints normalize_points(const Intrinsics& K, const Features& px) {
  NormalizedPoints xy;
  for (int i = 0; i < kNumPoints; ++i) xy.col(i) = K.normalize(px.col(i));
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

// What hvs, 2.5d and kd share: the goal points in normalized coordinates, the homography
// tracker (the previous iteration's normal, for the decomposition's choice), and per
// iteration the measured points, H (goal -> current, eq. 1) and the selected motion
// {R, t/d, n} (eq. 2).
class PlanarController : public Controller {
 public:
  PlanarController(const ControllerOptions& o, const HomographyTracker& tracker)
      : gains_(o.gains), K_(o.intrinsics), tracker_(tracker) {}

  void reset(const Goal& goal) override {
    xy_goal_ = normalize_points(K_, goal.px);
    tracker_.reset(goal.normal_goal);
  }

 protected:
  // False when there is no usable plane-distance estimate or homography (degenerate points,
  // no visible decomposition): the law then answers CommandStatus::kNumerical.
  bool measure(const Observation& obs, NormalizedPoints* xy, Eigen::Matrix3d* H,
               PlanarMotion* motion) {
    *xy = normalize_points(K_, obs.px);
    return obs.d_hat_m > 0 && tracker_.update(xy_goal_, *xy, H, motion) == HomographyStatus::kOk;
  }

  Gains gains_;
  Intrinsics K_;
  HomographyTracker tracker_;
  NormalizedPoints xy_goal_;
};

}  // namespace vs
