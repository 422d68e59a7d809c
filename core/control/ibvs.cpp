// Classic image-based visual servoing, section 2.3: eqs. (5)-(7) with the stacked 8x6
// interaction matrix of the four points and its pseudo-inverse,
//   [v; w] = -Gamma L^+(s, Z^) (s - s*)        (eq. 7, standard sign convention)
// in normalized image coordinates (the controller's own, possibly wrong, intrinsics).
#include <memory>

#include "control/controller.h"
#include "control/interaction_matrix.h"
#include "control/least_squares.h"

namespace vs {
namespace {

class Ibvs final : public Controller {
 public:
  enum class Where { kCurrent, kDesired, kMean };

  explicit Ibvs(const ControllerOptions& o) : gains_(o.gains), K_(o.intrinsics) {
    where_ = o.interaction == "desired" ? Where::kDesired
             : o.interaction == "mean"  ? Where::kMean
                                        : Where::kCurrent;
  }

  void reset(const Goal& goal) override {
    for (int i = 0; i < kNumPoints; ++i) xy_goal_.col(i) = K_.normalize(goal.px.col(i));
    L_goal_ = stacked_interaction(xy_goal_, goal.z_m);
  }

  CommandStatus command(const Observation& obs, const Goal&, Twist* out) override {
    Eigen::Matrix<double, 2, kNumPoints> xy;
    for (int i = 0; i < kNumPoints; ++i) xy.col(i) = K_.normalize(obs.px.col(i));
    if (!xy.allFinite() || !(obs.z_hat_m.array() > 0).all()) return CommandStatus::kNumerical;

    StackedInteraction L;
    switch (where_) {
      case Where::kCurrent: L = stacked_interaction(xy, obs.z_hat_m); break;
      case Where::kDesired: L = L_goal_; break;
      case Where::kMean: L = 0.5 * (stacked_interaction(xy, obs.z_hat_m) + L_goal_); break;
    }
    const Twist::Vector6d u = pinv_solve<2 * kNumPoints, 6>(L, stacked_error(xy, xy_goal_));
    *out = Twist::from(-gains_.cwiseProduct(u));
    return out->finite() ? CommandStatus::kOk : CommandStatus::kNumerical;
  }

 private:
  Gains gains_;
  Intrinsics K_;
  Where where_ = Where::kCurrent;
  Eigen::Matrix<double, 2, kNumPoints> xy_goal_;
  StackedInteraction L_goal_;
};

}  // namespace

std::unique_ptr<Controller> make_ibvs(const ControllerOptions& o) {
  return std::make_unique<Ibvs>(o);
}

}  // namespace vs
