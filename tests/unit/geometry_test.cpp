#include <gtest/gtest.h>

#include "camera/pinhole.h"
#include "control/interaction_matrix.h"
#include "geometry/pose.h"
#include "scene/target.h"
#include "scene/task.h"

namespace vs {
namespace {

TEST(Target, GoalFeaturesAre79PixelsFromThePrincipalPoint) {
  // Section 4.1.3: "At the goal configuration, the distance of the feature points from the
  // principal point is 79 pixels."
  const Intrinsics K;
  const Target target;
  const Points3 P = target.points_goal();
  for (int i = 0; i < kNumPoints; ++i) {
    EXPECT_NEAR(K.project(P.col(i)).norm(), 79.0, 0.5);
  }
}

TEST(Pose, ExpOfPureRotationAndTranslation) {
  const Pose T = se3_exp(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d::Zero());
  EXPECT_TRUE(T.R.isIdentity(1e-15));
  EXPECT_TRUE(T.t.isApprox(Eigen::Vector3d(0.1, -0.2, 0.3)));
  const Pose Rz = se3_exp(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, M_PI / 2));
  EXPECT_TRUE(Rz.R.isApprox(rotation(Eigen::Vector3d::UnitZ(), M_PI / 2), 1e-12));
}

TEST(Pose, ExpMatchesIntegratedConstantBodyVelocity) {
  // exp(xi) is the flow of the constant body twist for unit time: integrate it finely.
  const Eigen::Vector3d v(0.3, -0.1, 0.2), w(0.4, 0.7, -0.5);
  Pose T;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d dw = w / n;
    const Eigen::Matrix3d dR = rotation(dw, dw.norm());
    T = T * Pose{dR, v / n};
  }
  const Pose E = se3_exp(v, w);
  EXPECT_TRUE(E.R.isApprox(T.R, 1e-6));
  EXPECT_LT((E.t - T.t).norm(), 1e-4);
}

TEST(Pose, ExpSmallAngleSeriesIsContinuous) {
  const Eigen::Vector3d v(1, 2, 3), w = Eigen::Vector3d(1, -1, 2).normalized();
  const Pose a = se3_exp(v, w * 0.9999e-6), b = se3_exp(v, w * 1.0001e-6);
  EXPECT_LT((a.t - b.t).norm(), 1e-9);
}

// Finite differences of the projection give the interaction matrix, eq. (6).
TEST(InteractionMatrix, MatchesFiniteDifferencesOfProjection) {
  const Target target;
  const Points3 P = target.points_goal();
  const Pose T0{rotation(Eigen::Vector3d(0.3, -0.5, 0.8), 0.4), Eigen::Vector3d(0.05, -0.1, 0.2)};
  const double h = 1e-6;
  for (int i = 0; i < kNumPoints; ++i) {
    const Eigen::Vector3d p = T0.inverse() * Eigen::Vector3d(P.col(i));
    const InteractionMatrix L = interaction_matrix(p.x() / p.z(), p.y() / p.z(), p.z());
    for (int j = 0; j < 6; ++j) {
      Eigen::Matrix<double, 6, 1> xi = Eigen::Matrix<double, 6, 1>::Zero();
      xi(j) = h;
      auto proj = [&](double s) {
        const Pose T = T0 * se3_exp(s * xi.head<3>(), s * xi.tail<3>());
        const Eigen::Vector3d q = T.inverse() * Eigen::Vector3d(P.col(i));
        return Eigen::Vector2d(q.x() / q.z(), q.y() / q.z());
      };
      const Eigen::Vector2d fd = (proj(1) - proj(-1)) / (2 * h);
      EXPECT_NEAR(fd.x(), L(0, j), 1e-6) << "point " << i << " dof " << j;
      EXPECT_NEAR(fd.y(), L(1, j), 1e-6) << "point " << i << " dof " << j;
    }
  }
}

TEST(Task, InitialPosesOfTheCanonicalTasks) {
  const Target target;
  Task t;
  t.kind = TaskKind::kOpticalAxisRotation;
  Pose T = initial_camera_pose(t, 90, target);
  EXPECT_NEAR(rotation_angle(T.R) * 180 / M_PI, 90, 1e-9);
  EXPECT_NEAR(T.t.norm(), 0, 1e-12);
  t.kind = TaskKind::kOpticalAxisTranslation;
  T = initial_camera_pose(t, 0.5, target);
  EXPECT_NEAR(T.t.z(), 0.5, 1e-12);  // toward the target: the plane is 0.9 m away
  t.kind = TaskKind::kFeatureRotation;
  T = initial_camera_pose(t, 30, target);
  // The camera stays 1.4 m from the target centre and looks at it.
  const Eigen::Vector3d c(0, 0, 1.4);
  const Eigen::Vector3d c_cam = T.inverse() * c;
  EXPECT_NEAR(c_cam.x(), 0, 1e-12);
  EXPECT_NEAR(c_cam.y(), 0, 1e-12);
  EXPECT_NEAR(c_cam.z(), 1.4, 1e-12);
  EXPECT_NEAR(rotation_angle(T.R) * 180 / M_PI, 30, 1e-9);
}

}  // namespace
}  // namespace vs
