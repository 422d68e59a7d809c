// IBVS with a velocity limit: a control law none of the paper's five is, built outside
// vsbench as a plugin (docs/EXTENDING.md).
//
// The command is the paper's IBVS (section 2.3, eq. 7),
//   u = -Gamma L^+(s, Z^) (s - s*),
// scaled down as a whole when its translation or rotation exceeds what a real camera mount
// can do in one iteration:
//   u <- u * min(1, v_max / |v|, w_max / |w|).
// Scaling the whole twist (not clipping each component) keeps the direction IBVS chose, so
// the features still move on straight lines in the image, only more slowly. Far from the goal
// (large rotations about the optical axis, where IBVS retreats) the limit bites; near the
// goal the law is IBVS itself.
//
// Any target: the goal and each observation carry the target's N points (4 for the paper's
// square, up to vs::kMaxTargetPoints). The law is written once for the column count Cols of
// camera/features.h and vs::PointCountDispatch (control/point_count.h) runs it with the paper's
// fixed 4-point types on a 4-point target (the built-in ibvs's arithmetic, digit for digit) and
// with run-time N types, whose storage lies inside the matrix, on any other.
//
// Options (the spec entry's `options:`):
//   v_max_m    largest translation per iteration, metres (default: no limit)
//   w_max_rad  largest rotation per iteration, radians (default: no limit)
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <vsbench/control/interaction_matrix.h>
#include <vsbench/control/least_squares.h>
#include <vsbench/control/plugin.h>
#include <vsbench/control/point_count.h>

namespace {

double limit(const vs::ControllerOptions& o, const std::string& key) {
  const auto it = o.params.find(key);
  if (it == o.params.end()) return std::numeric_limits<double>::infinity();
  if (!(it->second > 0)) throw std::invalid_argument(key + " must be > 0");
  return it->second;
}

template <int Cols>
class IbvsVelocityLimit final {
 public:
  using Points = vs::NormalizedPointsOf<Cols>;  // (X/Z, Y/Z), one column per point

  explicit IbvsVelocityLimit(const vs::ControllerOptions& o)
      : gains_(o.gains), K_(o.intrinsics), v_max_m_(limit(o, "v_max_m")),
        w_max_rad_(limit(o, "w_max_rad")) {
    for (const auto& [key, value] : o.params)
      if (key != "v_max_m" && key != "w_max_rad")
        throw std::invalid_argument("unknown option '" + key + "' (expected v_max_m, w_max_rad)");
  }

  void reset(const vs::Goal& goal) { xy_goal_ = normalized(goal.px); }

  vs::CommandStatus command(const vs::Observation& obs, const vs::Goal&, vs::Twist* out) {
    const Points xy = normalized(obs.px);
    if (!xy.allFinite() || !(obs.z_hat_m.array() > 0).all()) return vs::CommandStatus::kNumerical;
    const vs::StackedInteractionOf<Cols> L = vs::stacked_interaction(xy, obs.z_hat_m);
    const vs::Twist::Vector6d u =
        vs::pinv_solve<vs::stacked_rows_of(Cols), 6>(L, vs::stacked_error(xy, xy_goal_));
    *out = vs::Twist::from(-gains_.cwiseProduct(u));
    const double v = out->v.norm(), w = out->w.norm();
    double scale = 1.0;
    if (v > v_max_m_) scale = std::min(scale, v_max_m_ / v);
    if (w > w_max_rad_) scale = std::min(scale, w_max_rad_ / w);
    if (scale < 1.0) {
      out->v *= scale;
      out->w *= scale;
    }
    return out->finite() ? vs::CommandStatus::kOk : vs::CommandStatus::kNumerical;
  }

 private:
  Points normalized(const vs::FeaturesN& px) const {
    Points xy(2, px.cols());
    for (int i = 0; i < px.cols(); ++i) xy.col(i) = K_.normalize(px.col(i));
    return xy;
  }

  vs::Gains gains_;
  vs::Intrinsics K_;
  double v_max_m_, w_max_rad_;
  Points xy_goal_;
};

using IbvsVelocityLimitLaw = vs::PointCountDispatch<IbvsVelocityLimit>;

}  // namespace

VSBENCH_PLUGIN("ibvs_velocity_limit", IbvsVelocityLimitLaw)
