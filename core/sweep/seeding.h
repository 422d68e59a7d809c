// Per-episode noise seeds. An episode's noise depends on (spec seed, magnitude, depth mode,
// sigma, trial) only: not on the controller, so every controller is compared on the same noise
// draws (common random numbers), and not on thread count or shard. The task is left out on
// purpose (docs/SIMULATION.md, "Noise"): a spec has one task, and specs wanting independent
// draws give different seeds.
#pragma once

#include <cmath>
#include <cstdint>

#include "control/depth_estimate.h"

namespace vs {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Grid values are quantized to 1e-9 so that 0.1 from a {from, to, step} range and 0.1 typed in
// a list give the same seed.
inline std::uint64_t quantize(double v) {
  return static_cast<std::uint64_t>(std::llround(v * 1e9));
}

inline std::uint64_t episode_seed(std::uint64_t spec_seed, double magnitude, DepthMode depth,
                                  double sigma_px, int trial) {
  std::uint64_t h = splitmix64(spec_seed);
  h = splitmix64(h ^ quantize(magnitude));
  h = splitmix64(h ^ static_cast<std::uint64_t>(depth));
  h = splitmix64(h ^ quantize(sigma_px));
  h = splitmix64(h ^ static_cast<std::uint64_t>(trial));
  return h;
}

}  // namespace vs
