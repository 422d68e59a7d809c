// The building blocks of the control laws on N points (4..64), from first principles: the
// stacked interaction matrix against finite differences of the features of a moving camera,
// its run-time-N types against the paper's fixed 4-point ones, pinv_solve on 2N rows against
// the pseudo-inverse, and the homography and its decomposition on noise-free N-point targets
// (8 on a circle, 9 and 16 on grids, planes facing the camera and tilted) against the motion
// that made them.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>

#include "camera/pinhole.h"
#include "control/interaction_matrix.h"
#include "control/least_squares.h"
#include "geometry/pose.h"
#include "homography/decompose.h"
#include "homography/estimate.h"
#include "scene/target.h"

namespace vs {
namespace {

using XyN = NormalizedPointsOf<Eigen::Dynamic>;
using ZN = DepthsOf<Eigen::Dynamic>;

// A camera pose that sees the target from the side, rotated and displaced on every axis.
Pose general_pose() {
  Pose T;
  T.R = rotation(Eigen::Vector3d(0.3, -0.5, 0.8).normalized(), 0.35);
  T.t = Eigen::Vector3d(0.12, -0.07, 0.25);
  return T;
}

// A target tilted 25 deg about x and 15 about y: its plane's normal is not the optical axis.
Target tilted(TargetPoints points_in_plane) {
  const Eigen::Matrix3d R =
      rotation(Eigen::Vector3d::UnitY(), 0.26) * rotation(Eigen::Vector3d::UnitX(), 0.44);
  Target t;
  t.points_target_m = R * points_in_plane;
  return t;
}

// The normalized features of camera-frame points.
XyN normalized(const TargetPoints& P_cam) {
  XyN xy(2, P_cam.cols());
  for (int i = 0; i < P_cam.cols(); ++i) xy.col(i) = P_cam.col(i).hnormalized();
  return xy;
}

// The camera-frame points after the camera moves for time s with the body-frame twist (v, w):
// X(s) = exp(-s [w]x) (X - s v), whose derivative at 0 is dX/dt = -v - w x X, the motion of a
// fixed point seen from a camera with velocity v and angular velocity w (its own frame).
TargetPoints moved(const TargetPoints& P_cam, const Eigen::Matrix<double, 6, 1>& vw, double s) {
  const Eigen::Vector3d v = vw.head<3>(), w = vw.tail<3>();
  const Eigen::Matrix3d Rs =
      w.norm() > 0 ? Eigen::Matrix3d(Eigen::AngleAxisd(-s * w.norm(), w.normalized()))
                   : Eigen::Matrix3d::Identity();
  return Rs * (P_cam.colwise() - s * v);
}

TEST(InteractionMatrixN, MatchesFiniteDifferencesOfTheFeaturesOnNPoints) {
  const Eigen::Matrix<double, 6, 1> vw = (Eigen::Matrix<double, 6, 1>() << 0.03, -0.05, 0.08,
                                          0.2, -0.15, 0.3).finished();
  for (const Target& target : {tilted(Target::square_grid(0.1, 3)), tilted(Target::circle(0.1, 8)),
                               tilted(Target::square_grid(0.15, 4))}) {
    const TargetPoints P = points_in_camera(target.all_points_goal(), general_pose());
    const int N = static_cast<int>(P.cols());
    SCOPED_TRACE(N);
    const XyN xy = normalized(P);
    const ZN Z = P.row(2).transpose();
    const StackedInteractionOf<Eigen::Dynamic> L = stacked_interaction(xy, Z);
    ASSERT_EQ(L.rows(), 2 * N);
    const double h = 1e-5;
    const XyN fwd = normalized(moved(P, vw, h)), back = normalized(moved(P, vw, -h));
    const XyN fd = (fwd - back) / (2 * h);
    const StackedErrorOf<Eigen::Dynamic> predicted = L * vw;
    for (int i = 0; i < N; ++i)
      for (int r = 0; r < 2; ++r)  // central differences: O(h^2) ~ 1e-10 against ~0.1
        EXPECT_NEAR(predicted(2 * i + r), fd(r, i), 1e-9) << "point " << i << " row " << r;
    // A twist the features cannot tell from rest does not exist with 9+ points in general
    // position: L has full column rank.
    EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(L).rank(), 6);
  }
}

TEST(InteractionMatrixN, RunTimeNOnFourPointsIsThePapersFixedStack) {
  const Target target;  // the paper's square
  const Points3 P4 = points_in_camera(target.points_goal(), general_pose());
  Eigen::Matrix<double, 2, kNumPoints> xy4;
  for (int i = 0; i < kNumPoints; ++i) xy4.col(i) = P4.col(i).hnormalized();
  const Depths Z4 = P4.row(2).transpose();
  const XyN xy = xy4;
  const ZN Z = Z4;
  const StackedInteraction L4 = stacked_interaction(xy4, Z4);
  const StackedInteractionOf<Eigen::Dynamic> L = stacked_interaction(xy, Z);
  ASSERT_EQ(L.rows(), 8);
  EXPECT_EQ(Eigen::MatrixXd(L), Eigen::MatrixXd(L4));  // element formulas: bit for bit

  Eigen::Matrix<double, 2, kNumPoints> goal4 = xy4;
  goal4(0, 2) += 0.01;
  goal4(1, 3) -= 0.02;
  const XyN goal = goal4;
  const StackedError e4 = stacked_error(xy4, goal4);
  const StackedErrorOf<Eigen::Dynamic> e = stacked_error(xy, goal);
  EXPECT_EQ(Eigen::VectorXd(e), Eigen::VectorXd(e4));
  // Rows 2i, 2i+1 belong to point i: only point 2's x and point 3's y differ.
  for (int k = 0; k < 8; ++k) {
    if (k != 4 && k != 7) {
      EXPECT_EQ(e(k), 0.0) << k;
    }
  }
  EXPECT_NEAR(e(4), -0.01, 1e-15);
  EXPECT_NEAR(e(7), 0.02, 1e-15);

  // The same least-squares solution from the fixed and the run-time path (they form A^T A by
  // different products, so equal to round-off, not bit for bit).
  const Eigen::Matrix<double, 6, 1> u4 = pinv_solve<8, 6>(L4, e4);
  const Eigen::Matrix<double, 6, 1> u = pinv_solve<Eigen::Dynamic, 6>(L, e);
  EXPECT_LT((u - u4).norm(), 1e-12 * u4.norm());
}

TEST(InteractionMatrixN, PinvSolveOnTwoNRowsIsThePseudoInverse) {
  const TargetPoints P = points_in_camera(tilted(Target::square_grid(0.1, 4)).all_points_goal(),
                                          general_pose());
  const StackedInteractionOf<Eigen::Dynamic> L = stacked_interaction(normalized(P), ZN(P.row(2).transpose()));
  StackedErrorOf<Eigen::Dynamic> e(L.rows());
  for (int k = 0; k < e.rows(); ++k) e(k) = std::sin(1.7 * k + 0.3) * 0.05;  // not in L's range
  const Eigen::Matrix<double, 6, 1> u = pinv_solve<Eigen::Dynamic, 6>(L, e);
  const Eigen::MatrixXd A = L;
  const Eigen::VectorXd want = A.completeOrthogonalDecomposition().solve(Eigen::VectorXd(e));
  EXPECT_LT((u - want).norm(), 1e-10 * want.norm());
  // The residual is orthogonal to L's columns (the normal equations), to round-off.
  EXPECT_LT((A.transpose() * (A * u - Eigen::VectorXd(e))).norm(), 1e-12);
}

TEST(HomographyN, NoiseFreeNPointsGiveTheTrueHomographyAndMotion) {
  for (const Target& target :
       {Target{0.1, 1.4, Target::circle(0.1, 8)}, Target{0.1, 1.4, Target::square_grid(0.1, 3)},
        tilted(Target::square_grid(0.1, 4)), tilted(Target::circle(0.12, 8))}) {
    ASSERT_TRUE(target.planar());
    const TargetPoints P_goal = target.all_points_goal();
    const Pose T = general_pose();
    const TargetPoints P_cam = points_in_camera(P_goal, T);
    const Eigen::Matrix2Xd goal = normalized(P_goal), current = normalized(P_cam);
    // eq. (2): H = R (I - t n^T / d) with R = R_cur_goal, t the camera centre in the goal frame.
    const Eigen::Vector3d n = target.normal_goal();
    const double d = target.distance_goal_m();
    const Eigen::Matrix3d R = T.R.transpose();
    const Eigen::Matrix3d H_true = R * (Eigen::Matrix3d::Identity() - T.t * n.transpose() / d);
    SCOPED_TRACE(testing::Message() << P_goal.cols() << " points, n = " << n.transpose());
    for (HomographyMethod m : {HomographyMethod::kLinear, HomographyMethod::kRefined}) {
      Eigen::Matrix3d H;
      ASSERT_EQ(estimate_homography(goal, current, m, &H), HomographyStatus::kOk);
      EXPECT_LT((H - H_true).cwiseAbs().maxCoeff(), 1e-10) << homography_method_name(m);
      HomographyDecomposition dec;
      ASSERT_TRUE(decompose_homography(H, n, &dec));
      const int k = select_solution(dec, goal, current, n);
      ASSERT_GE(k, 0);
      const PlanarMotion& mo = dec.solutions[k];
      EXPECT_LT((mo.R - R).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((mo.t_over_d - T.t / d).norm(), 1e-9);
      EXPECT_LT((mo.n - n).norm(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace vs
