// Comparing grid values (magnitudes, sigma_px): the one rule for whether two numbers are one
// value of a spec's grid, wherever they were computed or read from.
#pragma once

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

namespace vs {

// Whether value `a` is the grid value `b`: equal to 1e-9 relative (absolute below 1), so that
// 0.3 from a {from, to, step} range, 0.3 written in a selection and 0.3 read back from a
// table are one value however each was computed. The one comparison of grid values:
// validation of selections against the grid, the record selection of the sweep, the
// expectations' where:, episodes.csv read back against the grid (merge, resume) and the
// pairing of two tables (vsrun compare). (The noise seed quantises grid values to 1e-9
// instead: sweep/seeding.h, a hash, not a comparison.)
inline bool same_grid_value(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

// The value of `sorted_grid` (ascending) that `v` is, or null. How far a grid value may be
// from `v` and still be it grows with that value's distance from `v` on either side, so only
// the nearest value below and the nearest above can be it: a binary search, not a scan, so
// that selections of 10^6 values against a grid of 10^6 stay O(n log n).
inline const double* grid_value_of(const std::vector<double>& sorted_grid, double v) {
  const auto above = std::lower_bound(sorted_grid.begin(), sorted_grid.end(), v);
  if (above != sorted_grid.end() && same_grid_value(v, *above)) return &*above;
  if (above != sorted_grid.begin() && same_grid_value(v, *std::prev(above)))
    return &*std::prev(above);
  return nullptr;
}

// Whether `v` is a value of `sorted_grid` (ascending).
inline bool on_sorted_grid(const std::vector<double>& sorted_grid, double v) {
  return grid_value_of(sorted_grid, v) != nullptr;
}

}  // namespace vs
