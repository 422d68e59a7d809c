// Whether a lens' undistortion inverts its distortion over the field the camera images.
// Lens::undistort_px is OpenCV's fixed-point iteration (cv::undistortPoints), which converges
// only where the distortion is mild enough: a strong one (a large k1 over a wide image, a
// tangential p1 of 1) leaves the features it hands the controllers off the pinhole projection
// by pixels to metres of scene, and a law then "converges" to the wrong pose. The sensor
// undistorts every measured point (Lens::to_given), so the round trip must hold over every
// point it can measure: those in front of the camera, inside the fold radius (Lens::in_field)
// and on the finite image (Lens::on_image).
#pragma once

#include <Eigen/Core>

#include "camera/lens.h"

namespace vs {

struct UndistortionRoundTrip {
  // The largest distance, px, between a point's pinhole projection and its image pixel
  // undistorted (Lens::undistort_px of Lens::image_px); infinity where the iteration gave no
  // finite pixel. 0 without distortion.
  double worst_px = 0;
  Eigen::Vector2d worst_image_px = Eigen::Vector2d::Zero();  // the image pixel where it is
  int points = 0;                                            // points tried
};

// The round trip over the camera's field: along 360 rays from the principal point (normalized
// coordinates), 32 points evenly out to the farthest one the camera images on each ray (found
// to 1e-6 of its radius), the principal point itself, and the camera-frame points `P_cam`
// (z > 0; the target seen from the goal, say) that it images. Needs a finite image (on the
// infinite image plane the field is bounded by the fold radius alone, or r = 1e4).
UndistortionRoundTrip undistortion_round_trip(const Lens& lens,
                                              const Eigen::Ref<const Eigen::Matrix3Xd>& P_cam);

}  // namespace vs
