// The camera model: Brown-Conrady distortion against its formula and OpenCV's round trip, the
// finite image and the fold radius on the ideal camera, and the noise kinds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "camera/lens.h"
#include "camera/pixel_noise.h"
#include "camera/sensor.h"
#include "episode/episode.h"
#include "plant/kinematic_plant.h"
#include "scene/target.h"

namespace vs {
namespace {

Intrinsics vga() {
  Intrinsics K;
  K.focal_px = 800;
  K.u0_px = 319.5;
  K.v0_px = 239.5;
  K.width_px = 640;
  K.height_px = 480;
  return K;
}

// The model as OpenCV's documentation of projectPoints writes it, evaluated term by term.
Eigen::Vector2d brown_conrady(const Intrinsics& K, const Distortion& d, const Eigen::Vector3d& P) {
  const double x = P.x() / P.z(), y = P.y() / P.z();
  const double r2 = x * x + y * y;
  const double radial = 1 + d.k1 * r2 + d.k2 * r2 * r2 + d.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y;
  return {K.focal_px * xd + K.u0_px, K.focal_px * yd + K.v0_px};
}

Points3 random_points(std::mt19937_64& rng, double half_field) {
  std::uniform_real_distribution<double> xy(-half_field, half_field), z(0.5, 3.0);
  Points3 P;
  for (int i = 0; i < kNumPoints; ++i) {
    const double zz = z(rng);
    P.col(i) << xy(rng) * zz, xy(rng) * zz, zz;
  }
  return P;
}

const Distortion kBarrel{-0.28, 0.07, 0.001, -0.0015, 0.0};

TEST(Lens, DistortionIsOpenCVsBrownConradyModel) {
  std::mt19937_64 rng(3);
  const Intrinsics K = vga();
  for (const Distortion& d : {kBarrel, Distortion{0.12, -0.03, -0.002, 0.001, 0.01},
                              Distortion{0, 0, 0.004, 0, 0}}) {
    const Lens lens(K, d, true);
    for (int rep = 0; rep < 20; ++rep) {
      const Points3 P = random_points(rng, 0.45);
      Features px;
      lens.image_px(P, px);
      for (int i = 0; i < kNumPoints; ++i)
        EXPECT_NEAR((px.col(i) - brown_conrady(K, d, P.col(i))).norm(), 0.0, 1e-9);
    }
  }
}

TEST(Lens, UndistortInvertsDistortToAMillionthOfAPixel) {
  std::mt19937_64 rng(5);
  const Intrinsics K = vga();
  for (const Distortion& d : {kBarrel, Distortion{0.12, -0.03, -0.002, 0.001, 0.01}}) {
    const Lens lens(K, d, true);
    double worst = 0;
    for (int rep = 0; rep < 50; ++rep) {
      const Points3 P = random_points(rng, 0.4);
      Features px;
      lens.image_px(P, px);
      // The distortion moves these points by pixels to tens of pixels...
      Features pin;
      for (int i = 0; i < kNumPoints; ++i) pin.col(i) = K.project(P.col(i));
      if (rep == 0) {
        EXPECT_GT((px - pin).colwise().norm().maxCoeff(), 1.0);
      }
      lens.undistort_px(px);
      // ...and undistortPoints brings them back onto the pinhole projection.
      worst = std::max(worst, (px - pin).colwise().norm().maxCoeff());
    }
    EXPECT_LT(worst, 1e-6);
  }
}

TEST(Lens, WithoutDistortionEveryFunctionIsThePinholeBitForBit) {
  std::mt19937_64 rng(7);
  const Intrinsics K = vga();
  const Lens lens(K, Distortion{}, true);
  const Points3 P = random_points(rng, 0.3);
  Features px, given, image;
  lens.image_px(P, px);
  lens.features(P, &given, &image);
  for (int i = 0; i < kNumPoints; ++i) {
    const Eigen::Vector2d p = K.project(P.col(i));
    EXPECT_EQ(px(0, i), p.x());
    EXPECT_EQ(px(1, i), p.y());
    EXPECT_EQ(given.col(i), p);
    EXPECT_EQ(image.col(i), p);
  }
  Features copy = px;
  lens.to_given(&copy);
  EXPECT_EQ(copy, px);
  EXPECT_TRUE(lens.in_field(Eigen::Vector3d(1e6, 0, 1)));
}

TEST(Lens, FoldRadiusIsWhereTheRadialMapStopsIncreasing) {
  // r (1 + k1 r^2): derivative 1 + 3 k1 r^2 = 0 at r = 1 / sqrt(-3 k1).
  const Distortion d{-0.5, 0, 0, 0, 0};
  EXPECT_NEAR(fold_radius(d), 1.0 / std::sqrt(1.5), 1e-4);
  EXPECT_TRUE(std::isinf(fold_radius(Distortion{0.1, 0, 0, 0, 0})));
  // Beyond r = 10 (a wide-angle lens): 1 + 3 k1 r^2 = 0 at r = sqrt(1 / 0.003) = 18.257...
  const double wide = fold_radius(Distortion{-0.001, 0, 0, 0, 0});
  EXPECT_NEAR(wide, std::sqrt(1 / 0.003), 1e-9);
  const double h = 1e-6;  // the derivative of the radial map changes sign there
  EXPECT_GT(distorted_radius(Distortion{-0.001, 0, 0, 0, 0}, wide) -
                distorted_radius(Distortion{-0.001, 0, 0, 0, 0}, wide - h), 0);
  EXPECT_LT(distorted_radius(Distortion{-0.001, 0, 0, 0, 0}, wide + h) -
                distorted_radius(Distortion{-0.001, 0, 0, 0, 0}, wide), 0);
  const Lens lens(vga(), d, true);
  EXPECT_TRUE(lens.in_field(Eigen::Vector3d(0.8, 0, 1)));
  EXPECT_FALSE(lens.in_field(Eigen::Vector3d(0.83, 0, 1)));
}

TEST(IdealCamera, GivesUndistortedOrImagePixelsAsTheLensSays) {
  std::mt19937_64 rng(9);
  const Intrinsics K = vga();
  const Points3 P = random_points(rng, 0.25);
  Features truth, measured, pin, img;
  for (int i = 0; i < kNumPoints; ++i) {
    pin.col(i) = K.project(P.col(i));
    img.col(i) = brown_conrady(K, kBarrel, P.col(i));
  }
  IdealCamera undistorting(Lens(K, kBarrel, true), NoiseModel{});
  undistorting.reset(1);
  ASSERT_EQ(undistorting.measure(P, &truth, &measured), SenseStatus::kOk);
  EXPECT_EQ(truth, pin);
  EXPECT_LT((measured - pin).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(undistorting.noise_free(P), pin);

  IdealCamera raw(Lens(K, kBarrel, false), NoiseModel{});
  raw.reset(1);
  ASSERT_EQ(raw.measure(P, &truth, &measured), SenseStatus::kOk);
  EXPECT_LT((truth - img).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(measured, truth);
}

TEST(IdealCamera, PointOffTheFiniteImageIsLost) {
  const Intrinsics K = vga();
  IdealCamera cam(K, 0.0);
  cam.reset(0);
  Points3 P;
  P << -0.1, 0.1, 0.1, -0.1,
       -0.1, -0.1, 0.1, 0.1,
        1, 1, 1, 1;
  Features truth, measured;
  EXPECT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kOk);
  // u = 800 x + 319.5 leaves the image at x = 320 / 800 = 0.4 (the right edge is at 639.5).
  P(0, 1) = 0.3999;
  EXPECT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kOk);
  P(0, 1) = 0.4001;
  EXPECT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kFeatureLost);
  EXPECT_EQ(measured, truth);  // the metrics still see finite features
  // The infinite image plane (the paper's) never loses it.
  IdealCamera paper(Intrinsics{}, 0.0);
  paper.reset(0);
  P(0, 1) = 40;
  EXPECT_EQ(paper.measure(P, &truth, &measured), SenseStatus::kOk);
}

TEST(IdealCamera, FeatureLostEndsAnEpisodeOnTheKinematicPlant) {
  // Optical-axis rotation of 45 deg with the square's corners near the image's corners: a
  // rotated corner leaves the 640x480 image, which the infinite image plane would not notice.
  EpisodeSetup setup;
  setup.target.half_size_m = 0.3;
  setup.target.depth_m = 1.4;
  Episode ep;
  ep.T_goal_cam_initial.R = rotation(Eigen::Vector3d::UnitZ(), M_PI / 4);
  auto ibvs = [] {
    ControllerOptions o;
    o.intrinsics = vga();
    return make_controller("ibvs", o);
  };
  KinematicPlant plant;
  IdealCamera finite(vga(), 0.0);
  const EpisodeResult lost = run_episode(ep, setup, *ibvs(), plant, finite, nullptr);
  EXPECT_EQ(lost.outcome, Outcome::kFeatureLost);
  EXPECT_EQ(lost.iterations, 0);
  Intrinsics infinite = vga();
  infinite.width_px = infinite.height_px = 0;
  IdealCamera paper(infinite, 0.0);
  KinematicPlant plant2;
  EXPECT_EQ(run_episode(ep, setup, *ibvs(), plant2, paper, nullptr).outcome, Outcome::kConverged);
}

TEST(PixelNoise, GaussianKindIsThePapersNoiseDrawForDraw) {
  NoiseModel m;
  m.sigma_px = 0.5;
  PixelNoise a(m, 42), b(0.5, 42);
  for (int k = 0; k < 10; ++k) {
    Features s = Features::Zero(), t = Features::Zero();
    a.apply(s);
    b.apply(t);
    EXPECT_EQ(s, t);
  }
}

TEST(PixelNoise, QuantizationRoundsToTheGrid) {
  NoiseModel m;
  m.kind = NoiseKind::kUniformQuantization;
  m.quantization_px = 1.0;
  PixelNoise n(m, 1);
  Features s;
  s << 0.49, 0.51, -0.49, 10.2,
       3.5001, -2.7, 7.0, 100.49;
  n.apply(s);
  Features want;
  want << 0, 1, 0, 10,
          4, -3, 7, 100;
  EXPECT_EQ(s, want);
  // With Gaussian noise first, the error to the truth is within half a step plus the noise,
  // and every coordinate is on the grid of 0.5 px.
  m.quantization_px = 0.5;
  m.sigma_px = 0.1;
  PixelNoise q(m, 2);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-100, 100);
  double mean_abs = 0;
  const int n_draws = 2000;
  for (int k = 0; k < n_draws; ++k) {
    Features f;
    for (int i = 0; i < kNumPoints; ++i) f.col(i) << u(rng), u(rng);
    Features g = f;
    q.apply(g);
    for (int i = 0; i < kNumPoints; ++i)
      for (int r = 0; r < 2; ++r) {
        EXPECT_EQ(std::fmod(std::abs(g(r, i)), 0.5), 0.0);
        mean_abs += std::abs(g(r, i) - f(r, i)) / (n_draws * 2 * kNumPoints);
      }
  }
  // E|U(-0.25, 0.25) + N(0, 0.1)| = 0.1450 (2e6 Monte Carlo draws); 16000 draws of standard
  // deviation 0.099 give a standard error of 0.0008.
  EXPECT_NEAR(mean_abs, 0.1450, 0.004);
}

TEST(PixelNoise, OutliersMoveTheStatedFractionOfPointsByTheStatedSize) {
  NoiseModel m;
  m.kind = NoiseKind::kGaussianWithOutliers;
  m.sigma_px = 0.0;
  m.outlier_probability = 0.1;
  m.outlier_px = 30;
  PixelNoise n(m, 5);
  int moved = 0, total = 0;
  double max_offset = 0;
  for (int k = 0; k < 5000; ++k) {
    Features s = Features::Zero();
    n.apply(s);
    for (int i = 0; i < kNumPoints; ++i, ++total) {
      if (s.col(i).norm() > 0) ++moved;
      max_offset = std::max(max_offset, s.col(i).cwiseAbs().maxCoeff());
    }
  }
  // Binomial(20000, 0.1): mean 2000, standard deviation 42.
  EXPECT_NEAR(moved, 0.1 * total, 5 * 42);
  EXPECT_LE(max_offset, 30.0);
  EXPECT_GT(max_offset, 29.0);
  // Same seed, same draws.
  PixelNoise a(m, 9), b(m, 9);
  for (int k = 0; k < 100; ++k) {
    Features s = Features::Zero(), t = Features::Zero();
    a.apply(s);
    b.apply(t);
    ASSERT_EQ(s, t);
  }
}

}  // namespace
}  // namespace vs
