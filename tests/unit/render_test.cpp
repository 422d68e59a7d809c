// The rendered camera: blob centroids against the exact projection, lost features.
#include <gtest/gtest.h>

#include <random>

#include "camera/rendered_camera.h"
#include "scene/target.h"

namespace vs {
namespace {

// The experiment camera (docs/ARM.md): 640x480, f = 1200 px, principal point at the centre.
Intrinsics experiment_camera() {
  Intrinsics K;
  K.focal_px = 1200.0;
  K.u0_px = 319.5;
  K.v0_px = 239.5;
  K.width_px = 640;
  K.height_px = 480;
  return K;
}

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
