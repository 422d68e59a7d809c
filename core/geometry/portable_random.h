// Random draws that are the same on every platform: 53-bit uniforms from std::mt19937_64 (whose
// output the standard fixes) and Box-Muller normals on them (std::normal_distribution's
// algorithm is up to the standard library, and results must not depend on it).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace vs {

class PortableRandom {
 public:
  explicit PortableRandom(std::uint64_t seed) : rng_(seed) {}

  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {  // standard normal
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;  // (0, 1)
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    have_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 rng_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace vs
