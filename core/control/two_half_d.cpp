// 2 1/2 D visual servoing (Malis, Chaumette & Boudet 1999), section 2.4, eqs. (8)-(11).
//
// Error (eq. 8), for the reference image point m = (x, y) (ControllerOptions::reference_point):
//   e_v = (x - x*, y - y*, log rho),   e_w = theta u of R_goal_cur = R^T,
// with R = R_cur_goal from the homography decomposition (homography/decompose.h) and
//   rho = Z / Z* = det(H) (n^T m*) / (n_c^T m),  n_c = R n            (eq. 9)
// (H the Euclidean homography: det H = d_cur / d*, Z* = d* / (n^T m*), Z = d_cur / (n_c^T m)).
//
// Interaction, standard sign convention (d/dt e = L [v; w]):
//   d/dt e_v = (1/Z) A v + L_vw w,  A = [-1 0 x; 0 -1 y; 0 0 -1],
//   L_vw = [xy  -(1+x^2)  y;  1+y^2  -xy  -x;  -y  x  0],
//   d/dt e_w = L_w w with L_w e_w = e_w (Malis), hence the identity block of eq. (11).
// Control (eqs. 10-11), the gain on each Cartesian DOF and the coupling term compensated with
// the rotation actually commanded:
//   w = -Gamma_w e_w
//   v = -Gamma_v (Z^ A^-1 e_v) - Z^ A^-1 L_vw w,      Z^ = d^* rho / (n*^T m*).
// For equal gains this is exactly -Gamma J~^-1 e of eq. (10). Z^ is eq. (11)'s d^* rho, the
// depth of the reference point; d^* = Observation::d_hat_m. The extra 1/(n*^T m*) is 1 for the
// paper's fronto-parallel goal and makes Z^ exact for any goal normal; it takes the goal's known
// normal n* (Goal::normal_goal), a constant of the goal image, not the decomposition's n: when
// t/d is at noise level (a rotation about the optical axis seen through pixel noise) that n is
// unobservable, and the tracker's choice can lie almost in the image plane, where n^T m* -> 0
// would turn the depth into thousands of metres or a negative number. rho itself stays sound
// then: eq. (9) is a ratio of two projections on the same n, and for a homography that maps m*
// onto m it equals (H m*)_z whatever solution was chosen.
// Depth modes (control/depth_estimate.h): `true` gives d^* = d*, so Z^ = d* rho / (n*^T m*) is
// the exact depth through the measured rho (the "embedded depth estimation" of section 2.4).
// A constant mode is a constant depth estimate: with option constant_depth "point" (default)
// Z^ is the constant estimate of the reference point (Z* for `goal`, Z0 for `initial`). The
// paper finds that "the use of constant depth ... causes it to fail about 20 deg sooner" than
// true depth (4.7) and that 2.5D is "markedly better when using true depth" (4.0): that needs
// a goal mode different from true, which d^* = d* times the measured rho could not be. With
// constant_depth "distance" Z^ = d^ rho / (n^T m*), d^ the mode's plane distance (d* or d0).
#include <cmath>
#include <memory>

#include "control/controller.h"
#include "control/homography_features.h"
#include "control/point_count.h"
#include "geometry/pose.h"

namespace vs {
namespace {

template <int Cols>
class TwoHalfD final : public PlanarLaw<Cols> {
 public:
  TwoHalfD(const ControllerOptions& o, const HomographyTracker& tracker)
      : PlanarLaw<Cols>(o, tracker), ref_(o.reference_point),
        constant_point_(o.constant_depth == "point") {}

  void reset(const Goal& goal) {
    PlanarLaw<Cols>::reset(goal);
    // A reference point the target does not have (the spec validation refuses it): every
    // command is then kNumerical.
    valid_ = ref_ < goal.px.cols();
    nms_goal_ = valid_ ? goal.normal_goal.normalized().dot(this->xy_goal_.col(ref_).homogeneous()) : 0;
  }

  CommandStatus command(const Observation& obs, const Goal&, Twist* out) {
    const Gains& gains_ = this->gains_;
    NormalizedPointsOf<Cols> xy;
    Eigen::Matrix3d H;
    PlanarMotion mo;
    if (!valid_) return CommandStatus::kNumerical;
    if (!this->measure(obs, &xy, &H, &mo)) return CommandStatus::kNumerical;
    const NormalizedPointsOf<Cols>& xy_goal_ = this->xy_goal_;

    const Eigen::Vector3d m = xy.col(ref_).homogeneous(), ms = xy_goal_.col(ref_).homogeneous();
    const double nms = mo.n.dot(ms), nm = (mo.R * mo.n).dot(m);
    const double rho = H.determinant() * nms / nm;  // eq. (9)
    if (!(rho > 0) || !std::isfinite(rho) || !(nms_goal_ > 0)) return CommandStatus::kNumerical;

    const double x = m.x(), y = m.y();
    const Eigen::Vector3d e_v(x - ms.x(), y - ms.y(), std::log(rho));  // eq. (8)
    const Eigen::Vector3d e_w = theta_u(mo.R.transpose());
    const bool constant = obs.depth != DepthMode::kTrue && constant_point_;
    const double Z = constant ? obs.z_hat_m(ref_) : obs.d_hat_m * rho / nms_goal_;  // d^* rho, eq. (11)
    if (!(Z > 0)) return CommandStatus::kNumerical;

    Eigen::Matrix3d Ainv, Lvw;
    Ainv << -1, 0, -x, 0, -1, -y, 0, 0, -1;
    Lvw << x * y, -(1 + x * x), y, 1 + y * y, -x * y, -x, -y, x, 0;

    out->w = -gains_.tail<3>().cwiseProduct(e_w);
    out->v = -gains_.head<3>().cwiseProduct(Z * (Ainv * e_v)) - Z * (Ainv * (Lvw * out->w));
    return out->finite() ? CommandStatus::kOk : CommandStatus::kNumerical;
  }

 private:
  int ref_;
  bool constant_point_;
  double nms_goal_ = 1;  // n*^T m* of the reference point, goal normal (set by reset)
  bool valid_ = true;    // the target has the reference point
};

}  // namespace

std::unique_ptr<Controller> make_two_half_d(const ControllerOptions& o) {
  HomographyTracker t;
  if (!make_homography_tracker(o, &t) || o.reference_point < 0 ||
      o.reference_point >= kMaxTargetPoints)
    return nullptr;
  return std::make_unique<PointCountDispatch<TwoHalfD>>(o, t);
}

}  // namespace vs
