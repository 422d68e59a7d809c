// The rendered camera: blob centroids against the exact projection, lost features.
#include <gtest/gtest.h>

#include <random>

#include "camera/rendered_camera.h"
#include "scene/target.h"
#include "test_camera.h"

namespace vs {
namespace {

using test::experiment_camera;  // tests/unit/test_camera.h

// The paper's experiment target (5.08 cm square) seen from camera pose T_goal_cam.
Points3 target_seen_from(const Pose& T_goal_cam) {
  const Target target{0.0254, 0.60};
  return points_in_camera(target.points_goal(), T_goal_cam);
}

// Area centroid of a dense projected rim polygon (shoelace formula): the exact centroid of the
// dot's image, independent of the renderer.
Eigen::Vector2d projected_disc_centroid(const Intrinsics& K, const Eigen::Vector3d& c,
                                        const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                                        double r) {
  constexpr int N = 4000;
  std::vector<Eigen::Vector2d> p(N);
  for (int k = 0; k < N; ++k) {
    const double phi = 2 * M_PI * k / N;
    p[k] = K.project(c + r * (std::cos(phi) * e1 + std::sin(phi) * e2));
  }
  double A = 0;
  Eigen::Vector2d C = Eigen::Vector2d::Zero();
  for (int k = 0; k < N; ++k) {
    const Eigen::Vector2d& a = p[k];
    const Eigen::Vector2d& b = p[(k + 1) % N];
    const double cr = a.x() * b.y() - b.x() * a.y();
    A += cr;
    C += (a + b) * cr;
  }
  return C / (3.0 * A);
}

TEST(RenderedCamera, FrontoParallelDotCentroidWithinATenthOfAPixel) {
  // A dot parallel to the image plane projects to a circle centred on the projection of its
  // centre, so the blob centroid must land on the exact projection.
  RenderedCamera cam(experiment_camera());
  cam.reset(1);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> shift(-0.05, 0.05);  // metres: many sub-pixel phases
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Pose T;
    T.t = Eigen::Vector3d(shift(rng), shift(rng), 0.5 * shift(rng));
    Features truth, measured;
    ASSERT_EQ(cam.measure(target_seen_from(T), &truth, &measured), SenseStatus::kOk);
    worst = std::max(worst, (measured - truth).colwise().norm().maxCoeff());
  }
  EXPECT_LT(worst, 0.1);
  RecordProperty("worst_centroid_error_px", std::to_string(worst));
}

TEST(RenderedCamera, TiltedDotCentroidMatchesTheProjectedEllipse) {
  // Under perspective a tilted disc's image centroid is not the image of its centre; it is the
  // area centroid of the projected rim, computed here independently.
  const Intrinsics K = experiment_camera();
  RenderedCamera cam(K);
  cam.reset(1);
  for (double deg : {20.0, 40.0}) {
    Pose T;  // camera rotated about the target centre (the feature_rotation task)
    const Eigen::Matrix3d Rf = rotation(Eigen::Vector3d::UnitY(), deg * M_PI / 180);
    const Eigen::Vector3d c(0, 0, 0.6);
    T.R = Rf.transpose();
    T.t = c - Rf.transpose() * c;
    const Points3 P = target_seen_from(T);
    Features truth, measured;
    ASSERT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kOk);
    const Eigen::Vector3d e1 = (P.col(1) - P.col(0)).normalized();
    const Eigen::Vector3d n = (P.col(1) - P.col(0)).cross(P.col(3) - P.col(0)).normalized();
    for (int i = 0; i < kNumPoints; ++i) {
      const Eigen::Vector2d expected =
          projected_disc_centroid(K, P.col(i), e1, n.cross(e1), cam.config().dot_radius_m);
      EXPECT_LT((measured.col(i) - expected).norm(), 0.1) << deg << " deg, point " << i;
    }
  }
}

// A target of its own points: one dot per point, each centroid on the area centroid of its
// own projected disc (computed independently above), so the features come in the target's point
// order, fronto-parallel at the goal and tilted or rolled away from it.
TEST(RenderedCamera, NDotsInTheirOrder) {
  const Intrinsics K = experiment_camera();
  RenderedCamera cam(K);
  cam.reset(1);
  for (const TargetPoints& shape : {Target::square_grid(0.0254, 3), Target::circle(0.0254, 8)}) {
    Target target;
    target.depth_m = 0.6;
    target.points_target_m = shape;
    const Eigen::Vector3d c(0, 0, 0.6);
    for (int pose = 0; pose < 3; ++pose) {
      Pose T;
      if (pose == 1) {  // tilted 30 deg about the target's centre (the feature_rotation task)
        const Eigen::Matrix3d Rf = rotation(Eigen::Vector3d::UnitX(), 30 * M_PI / 180);
        T.R = Rf.transpose();
        T.t = c - Rf.transpose() * c;
      } else if (pose == 2) {  // rolled 100 deg about the optical axis and off-centre
        T.R = rotation(Eigen::Vector3d::UnitZ(), 100 * M_PI / 180);
        T.t = Eigen::Vector3d(0.013, -0.021, 0.05);
      }
      const TargetPoints P = points_in_camera(target.all_points_goal(), T);
      FeaturesN truth, measured;
      ASSERT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kOk) << shape.cols() << " " << pose;
      ASSERT_EQ(measured.cols(), shape.cols());
      const Eigen::Vector3d n = T.R.transpose().col(2);  // the target plane's normal, camera frame
      const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
      for (int i = 0; i < P.cols(); ++i) {
        const Eigen::Vector2d expected =
            projected_disc_centroid(K, P.col(i), e1, e2, cam.config().dot_radius_m);
        EXPECT_LT((measured.col(i) - expected).norm(), 0.1)
            << shape.cols() << " points, pose " << pose << ", point " << i;
      }
    }
  }
}

// The goal image of a target checked before a run: apart, whole, found in order; and each way
// it fails.
TEST(RenderedCamera, GoalDotsOfATarget) {
  RenderedCamera cam(experiment_camera());
  Target grid;
  grid.depth_m = 0.6;
  grid.points_target_m = Target::square_grid(0.0254, 3);
  EXPECT_EQ(cam.goal_dots(grid.all_points_goal()).problem, GoalDots::Problem::kNone);
  // Points 8 mm apart carry dots of 4 mm radius that touch: points 0 and 1 are the first pair.
  Target tight = grid;
  tight.points_target_m = Target::square_grid(0.008, 3);
  GoalDots g = cam.goal_dots(tight.all_points_goal());
  EXPECT_EQ(g.problem, GoalDots::Problem::kOverlap);
  EXPECT_EQ(g.point, 0);
  EXPECT_EQ(g.other_point, 1);
  EXPECT_NEAR(g.spacing_m, 0.008, 1e-15);
  // A circle of 0.13 m radius at 0.6 m: point 2 (straight down, +y) is 260 px below the centre
  // of a 480 px high image; points 0 (+x: 260 + 8 px of the 320 px half width) and 1 (184 + 8
  // px down and right) are whole.
  Target wide;
  wide.depth_m = 0.6;
  wide.points_target_m = Target::circle(0.13, 8);
  g = cam.goal_dots(wide.all_points_goal());
  EXPECT_EQ(g.problem, GoalDots::Problem::kOffImage);
  EXPECT_EQ(g.point, 2);
  // Dots 8.4 mm apart at 3 m: 0.4 mm of gap is 0.16 px in the image, and the rims merge.
  Target far = grid;
  far.depth_m = 3.0;
  far.points_target_m = Target::square_grid(0.0084, 3);
  g = cam.goal_dots(far.all_points_goal());
  EXPECT_EQ(g.problem, GoalDots::Problem::kNotFound);
}

TEST(RenderedCamera, SensorNoiseIsSeededAndSmall) {
  RenderConfig cfg;
  cfg.noise_sigma_grey = 8.0;
  RenderedCamera a(experiment_camera(), cfg), b(experiment_camera(), cfg);
  a.reset(42);
  b.reset(42);
  const Points3 P = target_seen_from(Pose::Identity());
  Features ta, ma, tb, mb;
  double sum2 = 0;
  int n = 0;
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(a.measure(P, &ta, &ma), SenseStatus::kOk);
    ASSERT_EQ(b.measure(P, &tb, &mb), SenseStatus::kOk);
    EXPECT_EQ(ma, mb);  // same seed, same frames
    sum2 += (ma - ta).squaredNorm();
    n += 2 * kNumPoints;
  }
  // Noise of 8 grey levels on a 224-level dot of radius 8 px moves centroids by a few
  // hundredths of a pixel (rms): bounded well below the quantization-free 0.1 px claim.
  EXPECT_GT(std::sqrt(sum2 / n), 0.0);
  EXPECT_LT(std::sqrt(sum2 / n), 0.1);
}

TEST(RenderedCamera, DotAtTheImageEdgeIsLost) {
  RenderedCamera cam(experiment_camera());
  cam.reset(1);
  Features truth, measured;
  // Camera moved left until point 1 (top-right) nears the right edge at u = 639.
  Pose T;
  T.t.x() = -(639.0 - 319.5 - 50.8) / 1200.0 * 0.6;  // puts point 1's centre at u ~ 639
  EXPECT_EQ(cam.measure(target_seen_from(T), &truth, &measured), SenseStatus::kFeatureLost);
  T.t.x() = -(639.0 - 8.0 - 319.5 - 50.8 - 3.0) / 1200.0 * 0.6;  // whole dot 3 px inside
  EXPECT_EQ(cam.measure(target_seen_from(T), &truth, &measured), SenseStatus::kOk);
}

TEST(RenderedCamera, MergedDotsAreLost) {
  RenderedCamera cam(experiment_camera());
  cam.reset(1);
  Features truth, measured;
  // Dots of radius 4 mm on a square of half-size 3.5 mm overlap: fewer than four blobs.
  const Target small{0.0035, 0.6};
  EXPECT_EQ(cam.measure(small.points_goal(), &truth, &measured), SenseStatus::kFeatureLost);
  const Target apart{0.0060, 0.6};  // 4 mm gap between the rims: four blobs
  EXPECT_EQ(cam.measure(apart.points_goal(), &truth, &measured), SenseStatus::kOk);
}

TEST(RenderedCamera, PointBehindTheCameraIsLost) {
  RenderedCamera cam(experiment_camera());
  cam.reset(1);
  Points3 P = target_seen_from(Pose::Identity());
  P(2, 3) = -0.1;
  Features truth, measured;
  EXPECT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kFeatureLost);
}

}  // namespace
}  // namespace vs
