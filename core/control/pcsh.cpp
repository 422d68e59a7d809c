// The partitioned method of Corke & Hutchinson (PC&SH), section 2.6, eqs. (15)-(17).
//
// The optical-axis DOFs come from two image features of the target's N points (normalized
// coordinates):
//   sigma = sqrt(area of the polygon the points enclose), "the square root of the area of the
//     regular polygon enclosed by the feature points" (2.6): the polygon of the points in their
//     order when it is convex in the goal image (the paper's square, a circle; shoelace), else
//     their convex hull (a grid), as control/pcsh_area.h decides;
//   Tz = gamma_Tz ln(sigma* / sigma)                                         (eq. 15)
//     (the log-area law: sigma < sigma* means the camera is too far, Tz > 0 moves it toward
//     the target along +z);
//   theta = atan2(y_b - y_a, x_b - x_a), the angle of "the line segment connecting two points
//     in the image" from point a to point b (ControllerOptions::angle_points, default 0 -> 1:
//     the top edge of the square, the first two points of the top row of a grid),
//   wz = gamma_wz wrap(theta - theta*)                                       (eq. 16)
//     Eq. (16) reads gamma (theta* - theta) in the paper's convention; with the body-frame twist
//     of vsbench a camera rotated by +a about z sees the segment at theta* - a and must turn by
//     -a, hence theta - theta*. wrap() maps the difference into (-pi, pi], so an initial
//     rotation beyond 180 deg (task 1 runs to 210) is undone the short way (210 -> back by
//     -150, i.e. forward by 150); at exactly 180 deg the command is +pi (a choice: both ways are
//     equally short).
// The other four DOFs (eq. 17) by IBVS on the remaining feature motion:
//   r_xy = -Gamma_xy (J_xy^+ e) - J_xy^+ (J_z r_z),   r_z = (Tz, wz),  e = s - s* (2N-vector),
// J_xy, J_z the columns (vx, vy, wx, wy) and (vz, wz) of the stacked 2N x 6 interaction matrix
// (6) at the depth estimate Observation::z_hat_m. The gain multiplies the error term only: the
// motion J_z r_z that the z-partition will cause is subtracted in full (Corke & Hutchinson's
// f-dot is the desired feature velocity, i.e. the error already multiplied by the gain). With
// equal gains this equals Gamma J_xy^+ (-e - J_z r_z / gamma) of eq. (17).
//
// J_xy is badly conditioned for the paper's small centred target (vx and wy, vy and wx move
// the features almost alike), so round-off decides between near-equal solutions on symmetric
// starts: tests judge PC&SH by outcome class over a range, not run by run.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "control/controller.h"
#include "control/homography_features.h"
#include "control/interaction_matrix.h"
#include "control/least_squares.h"
#include "control/pcsh_area.h"
#include "control/point_count.h"

namespace vs {
namespace {

// Into (-pi, pi].
double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

template <int Cols>
class Pcsh final {
 public:
  explicit Pcsh(const ControllerOptions& o)
      : gains_(o.gains), K_(o.intrinsics), a_(o.angle_points[0]), b_(o.angle_points[1]) {}

  void reset(const Goal& goal) {
    // A segment the target does not have (the spec validation refuses it): every command is
    // then kNumerical.
    valid_ = a_ < goal.px.cols() && b_ < goal.px.cols();
    if (!valid_) return;
    xy_goal_ = normalize_points<Cols>(K_, goal.px);
    in_order_ = convex_in_order(xy_goal_);
    sigma_goal_ = std::sqrt(area(xy_goal_));
    theta_goal_ = angle(xy_goal_);
  }

  CommandStatus command(const Observation& obs, const Goal&, Twist* out) {
    constexpr int Rows = stacked_rows_of(Cols), MaxRows = 2 * max_points_of(Cols);
    if (!valid_) return CommandStatus::kNumerical;
    const NormalizedPointsOf<Cols> xy = normalize_points<Cols>(K_, obs.px);
    if (!xy.allFinite() || !(obs.z_hat_m.array() > 0).all()) return CommandStatus::kNumerical;
    const double a = area(xy);
    if (!(a > 1e-16) || !(sigma_goal_ > 0)) return CommandStatus::kNumerical;
    const double sigma = std::sqrt(a);
    const double Tz = gains_(2) * std::log(sigma_goal_ / sigma);           // eq. (15)
    const double wz = gains_(5) * wrap_angle(angle(xy) - theta_goal_);    // eq. (16)

    const StackedInteractionOf<Cols> L = stacked_interaction(xy, obs.z_hat_m);
    Eigen::Matrix<double, Rows, 4, 0, MaxRows, 4> Jxy(L.rows(), 4);
    Jxy << L.col(0), L.col(1), L.col(3), L.col(4);
    Eigen::Matrix<double, Rows, 2, 0, MaxRows, 2> Jz(L.rows(), 2);
    Jz << L.col(2), L.col(5);
    const StackedErrorOf<Cols> e = stacked_error(xy, xy_goal_);
    const StackedErrorOf<Cols> Jz_rz = Jz * Eigen::Vector2d(Tz, wz);
    const Eigen::Vector4d r_e = pinv_solve<Rows, 4>(Jxy, e);
    const Eigen::Vector4d r_z = pinv_solve<Rows, 4>(Jxy, Jz_rz);
    const Eigen::Vector4d g(gains_(0), gains_(1), gains_(3), gains_(4));
    const Eigen::Vector4d r = -g.cwiseProduct(r_e) - r_z;                  // eq. (17)
    out->v = Eigen::Vector3d(r(0), r(1), Tz);
    out->w = Eigen::Vector3d(r(2), r(3), wz);
    return out->finite() ? CommandStatus::kOk : CommandStatus::kNumerical;
  }

 private:
  double area(const NormalizedPointsOf<Cols>& p) const {
    return in_order_ ? polygon_area_in_order(p) : hull_area(p);
  }
  double angle(const NormalizedPointsOf<Cols>& p) const {
    const Eigen::Vector2d d = p.col(b_) - p.col(a_);
    return std::atan2(d.y(), d.x());
  }

  Gains gains_;
  Intrinsics K_;
  int a_, b_;
  bool valid_ = true;
  bool in_order_ = true;  // sigma's polygon: the points in order (else their hull)
  NormalizedPointsOf<Cols> xy_goal_;
  double sigma_goal_ = 0, theta_goal_ = 0;
};

}  // namespace

std::unique_ptr<Controller> make_pcsh(const ControllerOptions& o) {
  const int a = o.angle_points[0], b = o.angle_points[1];
  if (a < 0 || b < 0 || a >= kMaxTargetPoints || b >= kMaxTargetPoints || a == b) return nullptr;
  return std::make_unique<PointCountDispatch<Pcsh>>(o);
}

}  // namespace vs
