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

// False if o.homography or o.first_normal is not a known name (the spec validation refuses
// those before a controller is built; a factory given them returns nullptr).
inline bool make_homography_tracker(const ControllerOptions& o, HomographyTracker* out) {
  HomographyMethod m;
  FirstNormal f;
  if (!parse_homography_method(o.homography, &m) || !parse_first_normal(o.first_normal, &f))
    return false;
  *out = HomographyTracker(m, f);
  return true;
}

}  // namespace vs
