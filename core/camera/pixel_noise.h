// Noise on measured pixel coordinates, added to the image pixels before any undistortion.
//
// gaussian (the paper's, section 3.3): zero-mean Gaussian noise of standard deviation sigma_px,
//   independently on u and v of every point. The paper says "variance 0 to 0.8 pixels" but
//   labels its figures "standard deviation": vsbench's parameter is the standard deviation.
// uniform_quantization: the Gaussian noise, then each coordinate rounded to the nearest
//   multiple of quantization_px (1: the centre of the pixel the point falls in, pixel centres
//   at integers as in OpenCV). A detector without sub-pixel accuracy; its error is uniform in
//   +-quantization_px / 2 when the points move freely over the pixel grid.
// gaussian_with_outliers: the Gaussian noise, and each point of each frame, with probability
//   outlier_probability, moved by an offset drawn uniformly in +-outlier_px on u and on v (a
//   false match of the feature detector).
//
// Seeding: every kind draws from one stream restarted from the episode's seed, in point order,
// u before v, so two controllers given the same seed see the same noise at the same iteration.
#pragma once

#include <cmath>
#include <cstdint>
#include "camera/features.h"
#include "geometry/portable_random.h"

namespace vs {

enum class NoiseKind { kGaussian, kUniformQuantization, kGaussianWithOutliers };

struct NoiseModel {
  NoiseKind kind = NoiseKind::kGaussian;
  double sigma_px = 0.0;              // standard deviation of the Gaussian part, pixels
  double quantization_px = 1.0;       // uniform_quantization: the grid step, pixels
  double outlier_probability = 0.01;  // gaussian_with_outliers: per point and frame
  double outlier_px = 20.0;           // gaussian_with_outliers: half-width of the offset, pixels
};

class PixelNoise {
 public:
  PixelNoise(const NoiseModel& model, std::uint64_t seed) : m_(model), rng_(seed) {}
  // The paper's Gaussian noise of standard deviation sigma_px.
  PixelNoise(double sigma_px, std::uint64_t seed) : rng_(seed) { m_.sigma_px = sigma_px; }

  // Adds one fresh draw to every coordinate (any number of points, one column each). The draw
  // sequence depends only on the seed.
  template <class Derived>
  void apply(Eigen::MatrixBase<Derived>& s) {
    const int n = static_cast<int>(s.cols());
    if (m_.sigma_px > 0.0)
      for (int i = 0; i < n; ++i)
        for (int r = 0; r < 2; ++r) s(r, i) += m_.sigma_px * normal_();
    switch (m_.kind) {
      case NoiseKind::kGaussian: break;
      case NoiseKind::kUniformQuantization:
        for (int i = 0; i < n; ++i)
          for (int r = 0; r < 2; ++r)
            s(r, i) = m_.quantization_px * std::round(s(r, i) / m_.quantization_px);
        break;
      case NoiseKind::kGaussianWithOutliers:
        for (int i = 0; i < n; ++i) {
          if (!(uniform_() < m_.outlier_probability)) continue;
          for (int r = 0; r < 2; ++r) s(r, i) += m_.outlier_px * (2.0 * uniform_() - 1.0);
        }
        break;
    }
  }
  double sigma_px() const { return m_.sigma_px; }

 private:
  double uniform_() { return rng_.uniform(); }
  double normal_() { return rng_.normal(); }

  NoiseModel m_;
  PortableRandom rng_;
};

}  // namespace vs
