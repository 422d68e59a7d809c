// Comparing grid values (magnitudes, sigma_px) of a spec.
#pragma once

#include <algorithm>
#include <cmath>

namespace vs::spec {

// Whether value `a` is the grid value `b`: equal to 1e-9 relative (absolute below 1), so that
// 0.3 from a {from, to, step} range and 0.3 written in a selection are one value however each
// was computed. The one comparison of grid values: validation of selections against the grid,
// the record selection of the sweep, and the expectations' where:. (The noise seed quantises
// grid values to 1e-9 instead: sweep/seeding.h, a hash, not a comparison.)
inline bool same_grid_value(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

}  // namespace vs::spec
