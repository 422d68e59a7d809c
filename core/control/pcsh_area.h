// The area of the polygon a target's image points enclose: PC&SH's sigma^2 (eq. 15; "the
// square root of the area of the regular polygon enclosed by the feature points", section 2.6).
//
// Which polygon is decided once, on the goal image: when the points in their own order form a
// convex polygon there (the paper's square in image order, a circle), that polygon, its area
// the shoelace sum in point order at every iteration, summed exactly as the paper's 4-point law
// always summed it; otherwise (a grid, whose row-by-row order crosses itself; an order that is
// not the outline) the convex hull of the points, recomputed at every iteration (a point inside
// it adds nothing, which is what "enclosed" asks). Fixing the polygon at the goal keeps the
// feature continuous: near a retreat to infinity the noisy image of the square can cross
// itself, and switching to the hull there would change the law mid-episode.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "camera/features.h"

namespace vs {

namespace pcsh_area_detail {

inline double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

}  // namespace pcsh_area_detail

// The points in their order turn the same way at every vertex and go round once: a convex
// polygon (a star turns one way too, but goes round more than once).
template <class Points>
bool convex_in_order(const Points& p) {
  const int n = static_cast<int>(p.cols());
  if (n < 3) return false;
  int sign = 0;
  double turned = 0;  // total exterior angle: 2 pi once round, 4 pi for a pentagram
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = p.col(i), b = p.col((i + 1) % n), c = p.col((i + 2) % n);
    const double z = pcsh_area_detail::cross(a, b, c);
    if (!(z != 0)) return false;
    const int s = z > 0 ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
    const Eigen::Vector2d u = b - a, v = c - b;
    turned += std::abs(std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v)));
  }
  return turned < 3 * M_PI;
}

// Area of the polygon of the points in their order (shoelace), in the points' units squared.
template <class Points>
double polygon_area_in_order(const Points& p) {
  const int n = static_cast<int>(p.cols());
  double a = 0;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    a += p(0, i) * p(1, j) - p(0, j) * p(1, i);
  }
  return 0.5 * std::abs(a);
}

// Area of the convex hull of the points (Andrew's monotone chain, then the shoelace sum over
// the hull's vertices).
template <class Points>
double hull_area(const Points& p) {
  using pcsh_area_detail::cross;
  const int n = static_cast<int>(p.cols());
  if (n < 3) return 0;
  std::array<int, kMaxTargetPoints> order{};
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.begin() + n, [&](int i, int j) {
    return p(0, i) < p(0, j) || (p(0, i) == p(0, j) && p(1, i) < p(1, j));
  });
  std::array<int, 2 * kMaxTargetPoints> hull{};
  int k = 0;
  for (int pass = 0; pass < 2; ++pass) {  // the lower chain, then the upper
    const int start = k;
    for (int s = 0; s < n; ++s) {
      const int i = pass == 0 ? order[s] : order[n - 1 - s];
      while (k >= start + 2 && cross(p.col(hull[k - 2]), p.col(hull[k - 1]), p.col(i)) <= 0) --k;
      hull[k++] = i;
    }
    --k;  // each chain's last point starts the other
  }
  double a = 0;
  for (int h = 0; h < k; ++h) {
    const int i = hull[h], j = hull[(h + 1) % k];
    a += p(0, i) * p(1, j) - p(0, j) * p(1, i);
  }
  return 0.5 * std::abs(a);
}

}  // namespace vs
