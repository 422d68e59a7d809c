// The control laws' least-squares solve (control/least_squares.h) against first principles:
// the SVD's pseudo-inverse on a generic system, and the symmetry of task 1, where the exact
// solution of PC&SH's xy partition is zero (a rotation about the optical axis of the centred
// square moves no feature along vx, vy, wx or wy) and round-off must not invent one.
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "camera/pinhole.h"
#include "camera/pixel_noise.h"
#include "control/interaction_matrix.h"
#include "control/least_squares.h"
#include "scene/target.h"
#include "scene/task.h"

namespace vs {
namespace {

using Jxy = Eigen::Matrix<double, 2 * kNumPoints, 4>;

struct View {
  StackedInteraction L;
  StackedError e;
  Jxy xy_partition() const {
    Jxy J;
    J << L.col(0), L.col(1), L.col(3), L.col(4);
    return J;
  }
};

// The paper's target seen from `task` at `magnitude`, true depths, optional pixel noise.
View view(TaskKind kind, double magnitude, double sigma_px) {
  const Intrinsics K;
  const Target target;
  Task task;
  task.kind = kind;
  const Pose T = initial_camera_pose(task, magnitude, target);
  const Points3 P = target.points_goal(), Pc = points_in_camera(P, T);
  Features goal_px, px;
  for (int i = 0; i < kNumPoints; ++i) {
    goal_px.col(i) = K.project(P.col(i));
    px.col(i) = K.project(Pc.col(i));
  }
  if (sigma_px > 0) {
    PixelNoise noise(sigma_px, 11);
    noise.apply(px);
  }
  Eigen::Matrix<double, 2, kNumPoints> goal_xy, xy;
  for (int i = 0; i < kNumPoints; ++i) {
    goal_xy.col(i) = K.normalize(goal_px.col(i));
    xy.col(i) = K.normalize(px.col(i));
  }
  return {stacked_interaction(xy, Pc.row(2).transpose()), stacked_error(xy, goal_xy)};
}

template <int Cols>
Eigen::Matrix<double, Cols, 1> svd_solve(const Eigen::Matrix<double, 2 * kNumPoints, Cols>& A,
                                         const StackedError& b) {
  return A.jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(b);
}

TEST(LeastSquares, IsThePseudoInverseOnGenericSystems) {
  // cond(L) ~ 420 and cond(J_xy) ~ 380 for the paper's target: the normal equations lose
  // about cond^2 eps ~ 2e-11 relative (measured up to 5e-11 over real episodes).
  for (double sigma : {0.0, 0.5}) {
    const View v = view(TaskKind::kFeatureRotation, 40, sigma);
    const Eigen::Matrix<double, 6, 1> u = pinv_solve<2 * kNumPoints, 6>(v.L, v.e);
    EXPECT_LT((u - svd_solve<6>(v.L, v.e)).norm(), 1e-9 * u.norm()) << sigma;
    const Jxy J = v.xy_partition();
    const Eigen::Vector4d r = pinv_solve<2 * kNumPoints, 4>(J, v.e);
    EXPECT_LT((r - svd_solve<4>(J, v.e)).norm(), 1e-9 * r.norm()) << sigma;
    const Eigen::Matrix<double, 2 * kNumPoints, 3> Jw = v.L.rightCols<3>();
    const Eigen::Vector3d w = pinv_solve<2 * kNumPoints, 3>(Jw, v.e);
    EXPECT_LT((w - svd_solve<3>(Jw, v.e)).norm(), 1e-12 * w.norm()) << sigma;
  }
}

TEST(LeastSquares, KeepsTheSymmetryOfOpticalAxisRotationExactly) {
  // On task 1 the error is orthogonal to J_xy's columns; the normal equations form J_xy^T e
  // from products that cancel in pairs of opposite points, exactly, and return exactly zero.
  // An orthogonal factorization (Householder QR, COD, SVD) returns round-off (~1e-14 of
  // |J_xy^+| |e|) that PC&SH's unequal auto gains amplify into a camera translation of tenths
  // of a metre (docs/CONTROLLERS.md): this is why PC&SH solves by the normal equations.
  for (double mag = 15; mag <= 210; mag += 15) {
    const View v = view(TaskKind::kOpticalAxisRotation, mag, 0.0);
    ASSERT_GT(v.e.norm(), 0) << mag;
    const Eigen::Vector4d r = pinv_solve<2 * kNumPoints, 4>(v.xy_partition(), v.e);
    EXPECT_EQ(r, Eigen::Vector4d::Zero()) << mag << " deg: " << r.transpose();
  }
}

}  // namespace
}  // namespace vs
