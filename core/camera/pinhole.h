// Pinhole camera in pixels. The paper's camera (section 3.4): focal length 0.0078 m on 1e-5 m
// pixels, i.e. 780 px, principal point at the image origin, an infinite image plane.
#pragma once

#include <Eigen/Core>

namespace vs {

struct Intrinsics {
  double focal_px = 780.0;   // focal length in pixels (f / pixel pitch)
  double u0_px = 0.0;        // principal point, pixels
  double v0_px = 0.0;
  // Finite image (the arm experiments); 0 means the paper's infinite image plane.
  int width_px = 0;
  int height_px = 0;

  bool finite() const { return width_px > 0 && height_px > 0; }

  // Pixel of a point given in the camera frame (metres, z > 0 in front).
  Eigen::Vector2d project(const Eigen::Vector3d& p_cam) const {
    return {focal_px * p_cam.x() / p_cam.z() + u0_px, focal_px * p_cam.y() / p_cam.z() + v0_px};
  }
  // Normalized image coordinates (x, y) = (X/Z, Y/Z) of a pixel.
  Eigen::Vector2d normalize(const Eigen::Vector2d& px) const {
    return {(px.x() - u0_px) / focal_px, (px.y() - v0_px) / focal_px};
  }
  Eigen::Vector2d denormalize(const Eigen::Vector2d& xy) const {
    return {focal_px * xy.x() + u0_px, focal_px * xy.y() + v0_px};
  }
};

}  // namespace vs
