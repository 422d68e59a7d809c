// Zero-mean Gaussian noise on measured pixel coordinates (section 3.3). The paper says
// "variance 0 to 0.8 pixels" but labels its figures "standard deviation": vsbench's parameter
// is the standard deviation, sigma_px, applied independently to u and v of every point.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "camera/features.h"

namespace vs {

class PixelNoise {
 public:
  PixelNoise(double sigma_px, std::uint64_t seed) : sigma_px_(sigma_px), rng_(seed) {}

  // Adds one fresh draw to every coordinate. The draw sequence depends only on the seed, so
  // two controllers given the same seed see the same noise at the same iteration.
  void apply(Features& s) {
    if (sigma_px_ <= 0.0) return;
    for (int i = 0; i < kNumPoints; ++i)
      for (int r = 0; r < 2; ++r) s(r, i) += sigma_px_ * normal_();
  }
  double sigma_px() const { return sigma_px_; }

 private:
  // Box-Muller on our own uniform draws: std::normal_distribution's algorithm is up to the
  // standard library, and the results must be the same on every platform.
  double normal_() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    have_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

  double sigma_px_;
  std::mt19937_64 rng_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace vs
