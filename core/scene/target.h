// The planar target: four points at the corners of a square, centred on the goal camera's
// optical axis, in a plane facing the goal camera (section 3.4).
#pragma once

#include "camera/features.h"
#include "geometry/pose.h"

namespace vs {

struct Target {
  double half_size_m = 0.1;  // corners at (+-half, +-half); docs/SIMULATION.md on the paper's 0.1 m
  double depth_m = 1.4;      // distance of the plane from the goal camera, along its optical axis

  // Corners in the goal frame, in image order: top-left, top-right, bottom-right, bottom-left
  // (x right, y down). PC&SH's angle uses the segment from point 0 to point 1.
  Points3 points_goal() const {
    const double h = half_size_m, z = depth_m;
    Points3 P;
    P << -h, h, h, -h,
         -h, -h, h, h,
          z, z, z, z;
    return P;
  }
  // The plane n^T X = d in the goal frame: unit normal towards the camera's +z, distance d (m).
  Eigen::Vector3d normal_goal() const { return Eigen::Vector3d::UnitZ(); }
  double distance_goal_m() const { return depth_m; }
};

// The points seen from camera pose T_goal_cam: camera-frame coordinates, metres.
inline Points3 points_in_camera(const Points3& P_goal, const Pose& T_goal_cam) {
  const Eigen::Matrix3d Rt = T_goal_cam.R.transpose();
  return Rt * (P_goal.colwise() - T_goal_cam.t);
}

}  // namespace vs
