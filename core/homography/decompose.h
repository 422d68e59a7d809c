// Decomposition of the Euclidean homography, eq. (2): H = R (I - t n^T / d), and the choice of
// one solution among up to four.
//
// Frames and direction (all checked against ground truth in tests/unit/homography_test.cpp):
//  - the goal camera frame (*) is the reference; f = H f* maps goal points to current points;
//  - R = R_cur_goal: rotates goal-frame coordinates into the current camera frame. If the
//    current camera pose in the goal frame is T_goal_cam = {Rc, tc}, then R = Rc^T;
//  - t = tc: the position of the current camera centre in the goal frame (metres), so a point
//    X* (goal frame) has current-frame coordinates X = R (X* - t);
//  - n: unit normal of the target plane in the goal frame, n^T X* = d for points on the plane;
//  - d = d*: distance from the goal camera centre to the plane (metres). The homography only
//    gives t / d; the controllers scale it by their estimate d^ (eqs. 4, 12).
// Derivation: on the plane n^T X* / d = 1, so X = R (X* - t n^T X* / d) = R (I - t n^T/d) X*,
// and Z m = H Z* m* for the normalized points m = X/Z, m* = X*/Z*.
//
// The analytic decomposition is Ma, Soatto, Kosecka & Sastry (An Invitation to 3-D Vision,
// sec. 5.3.3), from the SVD of H: four solutions in two sign pairs {R, T, N}, {R, -T, -N}.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "homography/estimate.h"

namespace vs {

// One solution of eq. (2), in the frames described above.
struct PlanarMotion {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();   // R_cur_goal
  Eigen::Vector3d t_over_d = Eigen::Vector3d::Zero(); // current camera centre in goal frame / d*
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();       // plane normal, goal frame, unit
};

struct HomographyDecomposition {
  int count = 0;                       // number of solutions (0, 1 for pure rotation, or 4)
  std::array<PlanarMotion, 4> solutions;
  // H is a rotation (t/d = 0, within round-off): the normal is unobservable and every
  // solution carries the normal passed to decompose_homography as `fallback_normal`.
  bool pure_rotation = false;
};

// All solutions of eq. (2) for a Euclidean homography (see estimate.h: middle singular value
// 1, positive depth ratios). False if H is not finite. kClosedForm takes V and the singular
// values from a closed-form eigen-solve of H^T H, and the 3x3 SVD (kReference) where two
// eigenvalues lie within kClosedFormTie of the largest (the eigenvectors of a near-repeated
// eigenvalue lose accuracy; task 2's pure advance and retreat repeat them exactly) and for a
// pure rotation (which needs U).
bool decompose_homography(const Eigen::Matrix3d& H, const Eigen::Vector3d& fallback_normal,
                          HomographyDecomposition* out,
                          HomographySolver solver = HomographySolver::kReference);
// Relative gap between eigenvalues of H^T H below which kClosedForm defers to the SVD.
constexpr double kClosedFormTie = 1e-4;

// The rule (docs/CONTROLLERS.md): keep the solutions that put every goal point in front of the goal
// camera (n^T m*_i > 0, since Z*_i = d / (n^T m*_i) with d > 0) and in front of the current
// camera (Z_i = d_cur / (n_c^T m_i) > 0 with n_c = R n and d_cur / d = 1 - n^T t / d); among
// those, pick the one whose normal is closest (largest n . n_ref) to `n_ref`. If no solution
// passes the current-camera test (noise), the goal-camera test alone decides; if none passes
// that either (t/d at noise level, the normal unobservable), the normal closest to n_ref
// alone. Returns the index into out->solutions, or -1 if there is none.
int select_solution(const HomographyDecomposition& dec,
                    const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                    const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                    const Eigen::Vector3d& n_ref);

// The reference normal of the first iteration (option `first_normal`).
enum class FirstNormal {
  kGoalAxis,    // "goal_axis": the goal camera's optical axis [0, 0, 1]
  kGoalNormal,  // "goal_normal": the known goal plane normal n* (Goal::normal_goal)
};
const char* first_normal_name(FirstNormal f);
bool parse_first_normal(const std::string& s, FirstNormal* out);

}  // namespace vs
