// Classic image-based visual servoing, section 2.3: eqs. (5)-(7) with the stacked 2N x 6
// interaction matrix of the target's N points (eq. 6 for each point, stacked as the paper
// stacks its four: "concatenating the matrix J for three more feature points creates a matrix
// with full rank"; any N >= 4 in general position keeps it) and its pseudo-inverse,
//   [v; w] = -Gamma L^+(s, Z^) (s - s*)        (eq. 7, standard sign convention)
// in normalized image coordinates (the controller's own, possibly wrong, intrinsics).
#include <memory>

#include "control/controller.h"
#include "control/homography_features.h"
#include "control/interaction_matrix.h"
#include "control/least_squares.h"
#include "control/point_count.h"

namespace vs {
namespace {

template <int Cols>
class Ibvs final {
 public:
  enum class Where { kCurrent, kDesired, kMean };

  explicit Ibvs(const ControllerOptions& o) : gains_(o.gains), K_(o.intrinsics) {
    where_ = o.interaction == "desired" ? Where::kDesired
             : o.interaction == "mean"  ? Where::kMean
                                        : Where::kCurrent;
  }

  void reset(const Goal& goal) {
    xy_goal_ = normalize_points<Cols>(K_, goal.px);
    L_goal_ = stacked_interaction(xy_goal_, goal.z_m);
  }

  CommandStatus command(const Observation& obs, const Goal&, Twist* out) {
    const NormalizedPointsOf<Cols> xy = normalize_points<Cols>(K_, obs.px);
    if (!xy.allFinite() || !(obs.z_hat_m.array() > 0).all()) return CommandStatus::kNumerical;

    StackedInteractionOf<Cols> L;
    switch (where_) {
      case Where::kCurrent: L = stacked_interaction(xy, obs.z_hat_m); break;
      case Where::kDesired: L = L_goal_; break;
      case Where::kMean: L = 0.5 * (stacked_interaction(xy, obs.z_hat_m) + L_goal_); break;
    }
    const Twist::Vector6d u = pinv_solve<stacked_rows_of(Cols), 6>(L, stacked_error(xy, xy_goal_));
    *out = Twist::from(-gains_.cwiseProduct(u));
    return out->finite() ? CommandStatus::kOk : CommandStatus::kNumerical;
  }

 private:
  Gains gains_;
  Intrinsics K_;
  Where where_ = Where::kCurrent;
  NormalizedPointsOf<Cols> xy_goal_;
  StackedInteractionOf<Cols> L_goal_;
};

}  // namespace

std::unique_ptr<Controller> make_ibvs(const ControllerOptions& o) {
  return std::make_unique<PointCountDispatch<Ibvs>>(o);
}

}  // namespace vs
