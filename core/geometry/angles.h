// Degrees and radians: specs, results and the paper speak degrees; the code computes in
// radians. The one conversion each way.
#pragma once

#include <cmath>

namespace vs {

// deg * (pi / 180) and rad * 180 / pi: each is the arithmetic the results are computed with
// (the other association differs in the last bit, which changes episodes.csv).
constexpr double rad_from_deg(double deg) { return deg * (M_PI / 180.0); }
constexpr double deg_from_rad(double rad) { return rad * 180.0 / M_PI; }

}  // namespace vs
