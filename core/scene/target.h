// The target: the paper's four points at the corners of a square, centred on the goal camera's
// optical axis, in a plane facing the goal camera (section 3.4); or any N points (4..64) given
// in the target frame: an n x n grid on the square, a circle, or a list.
//
// The target frame: origin on the goal camera's optical axis at depth_m, axes those of the
// goal camera (x right, y down, z away from the camera). A point X_t of the target is at
// X_t + (0, 0, depth_m) in the goal frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "camera/features.h"
#include "geometry/pose.h"

namespace vs {

// Points of a target, one column per point, metres; storage for kMaxTargetPoints, never on the
// heap.
using TargetPoints = Points3N;

struct Target {
  double half_size_m = 0.1;  // corners at (+-half, +-half); docs/SIMULATION.md on the paper's 0.1 m
  double depth_m = 1.4;      // distance of the target frame from the goal camera, along its axis
  // The points in the target frame; none: the paper's square of half_size_m.
  TargetPoints points_target_m = TargetPoints(3, 0);

  int size() const { return points_target_m.cols() == 0 ? kNumPoints : int(points_target_m.cols()); }

  // The paper's corners in the goal frame, in image order: top-left, top-right, bottom-right,
  // bottom-left (x right, y down). PC&SH's angle uses the segment from point 0 to point 1.
  // A target of other points: them, when there are four (the fixed 4-point types).
  Points3 points_goal() const {
    if (points_target_m.cols() == kNumPoints) return all_points_goal();
    const double h = half_size_m, z = depth_m;
    Points3 P;
    P << -h, h, h, -h,
         -h, -h, h, h,
          z, z, z, z;
    return P;
  }
  // Every point in the goal frame, any N.
  TargetPoints all_points_goal() const {
    if (points_target_m.cols() == 0) return points_goal();
    TargetPoints P = points_target_m;
    P.row(2).array() += depth_m;
    return P;
  }
  // The points in the goal frame in the types of Cols points (camera/features.h): points_goal()
  // for a target of four, all_points_goal() for N.
  template <int Cols>
  Points3Of<Cols> points_goal_of() const {
    if constexpr (Cols == kNumPoints) return points_goal();
    else return all_points_goal();
  }

  // The plane n^T X = d in the goal frame through a planar target: unit normal with d > 0
  // (the goal camera in front of the plane), distance d (m). The paper's square: n = +z,
  // d = depth_m. A target that is not planar: the plane z = depth_m of the target frame.
  Eigen::Vector3d normal_goal() const {
    Eigen::Vector3d n;
    double d;
    return fitted_plane(&n, &d) ? n : Eigen::Vector3d::UnitZ();
  }
  double distance_goal_m() const {
    Eigen::Vector3d n;
    double d;
    return fitted_plane(&n, &d) ? d : depth_m;
  }
  // All points within 1e-9 of the extent of the target from one plane (the paper's square is).
  bool planar() const {
    Eigen::Vector3d n;
    double d;
    return points_target_m.cols() == 0 || fitted_plane(&n, &d);
  }

  // An n x n grid on the square [-half, half]^2 of the target plane, row by row from the top
  // left (x right, y down).
  static TargetPoints square_grid(double half_m, int n) {
    TargetPoints P(3, n * n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c)
        // (2c - (n-1)) / (n-1) is exactly -1 and 1 at the ends and antisymmetric about the
        // centre, so the outer points are at exactly +-half_m and the grid is symmetric.
        P.col(r * n + c) << half_m * ((2.0 * c - (n - 1)) / (n - 1)),
            half_m * ((2.0 * r - (n - 1)) / (n - 1)), 0.0;
    return P;
  }
  // n points evenly on a circle of radius r in the target plane, the first on +x, then with
  // increasing angle (clockwise in the image: y points down).
  static TargetPoints circle(double radius_m, int n) {
    TargetPoints P(3, n);
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * M_PI * k / n;
      P.col(k) << radius_m * std::cos(a), radius_m * std::sin(a), 0.0;
    }
    return P;
  }

 private:
  // The least-squares plane of the custom points, when they lie on it to within 1e-9 of their
  // extent; false for the paper's square (no custom points) and for a target that is not planar.
  bool fitted_plane(Eigen::Vector3d* n, double* d) const {
    const int N = int(points_target_m.cols());
    if (N < 3) return false;
    const TargetPoints P = all_points_goal();
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i = 0; i < N; ++i) c += P.col(i);
    c /= N;
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();  // scatter of the points about c
    double extent = 0;
    for (int i = 0; i < N; ++i) {
      const Eigen::Vector3d q = P.col(i) - c;
      S += q * q.transpose();
      extent = std::max(extent, q.norm());
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
    *n = es.eigenvectors().col(0);
    if (!(extent > 0)) return false;
    for (int i = 0; i < N; ++i)
      if (std::abs(n->dot(P.col(i) - c)) > 1e-9 * extent) return false;
    *d = n->dot(c);
    if (*d < 0) {
      *n = -*n;
      *d = -*d;
    }
    return true;
  }
};

// The points seen from camera pose T_goal_cam: camera-frame coordinates, metres (any N).
template <int Cols, int MaxCols>
Eigen::Matrix<double, 3, Cols, 0, 3, MaxCols> points_in_camera(
    const Eigen::Matrix<double, 3, Cols, 0, 3, MaxCols>& P_goal, const Pose& T_goal_cam) {
  const Eigen::Matrix3d Rt = T_goal_cam.R.transpose();
  return Rt * (P_goal.colwise() - T_goal_cam.t);
}

}  // namespace vs
