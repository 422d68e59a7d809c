// The method of Deguchi (KD), section 2.5, eqs. (12)-(13).
//
// Translation from the homography (eq. 12): T = d^ t, t = t/d* the current camera centre in the
// goal frame (homography/decompose.h), d^ = Observation::d_hat_m, "an estimate of the distance
// from the camera goal position to the plane" (d* in the true and goal modes), turned
// into the camera frame as in HVS:
//   v = -Gamma_v (R T),   R = R_cur_goal.
// Rotation from the image (eq. 13): the rotation that makes the features move as -Gamma e once
// the feature motion caused by v is accounted for,
//   w = -Gamma_w (J_w^+ e) - J_w^+ (J_v v),       e = s - s* (normalized, 2N-vector),
// J_v, J_w the translational and rotational columns of the stacked 2N x 6 interaction matrix (6),
// "J_w and J_v the same as eq. (10)", i.e. "the translational and rotational portions of the
// standard image Jacobian (6)". J_v's depths are therefore the depth mode's estimate of each
// point, Observation::z_hat_m (option jv_depth: "estimate", the default). With jv_depth:
// "homography" they are eq. (10)'s model Z_i = d^ rho_i / (n^T m*_i), rho_i = (H m*_i)_z from
// the Euclidean homography, exact when d^ = d*; as v is also proportional to d^, d^ then
// cancels in J_v v and KD's rotation no longer depends on the depth mode.
#include <cmath>
#include <memory>

#include "control/controller.h"
#include "control/homography_features.h"
#include "control/interaction_matrix.h"
#include "control/least_squares.h"
#include "control/point_count.h"
#include "geometry/pose.h"

namespace vs {
namespace {

template <int Cols>
class Kd final : public PlanarLaw<Cols> {
 public:
  Kd(const ControllerOptions& o, const HomographyTracker& tracker)
      : PlanarLaw<Cols>(o, tracker), jv_from_homography_(o.jv_depth == "homography") {}

  CommandStatus command(const Observation& obs, const Goal&, Twist* out) {
    constexpr int Rows = stacked_rows_of(Cols);
    using Columns3 = Eigen::Matrix<double, Rows, 3, 0, 2 * max_points_of(Cols), 3>;
    const Gains& gains_ = this->gains_;
    const NormalizedPointsOf<Cols>& xy_goal_ = this->xy_goal_;
    NormalizedPointsOf<Cols> xy;
    Eigen::Matrix3d H;
    PlanarMotion mo;
    if (!this->measure(obs, &xy, &H, &mo)) return CommandStatus::kNumerical;

    out->v = -gains_.head<3>().cwiseProduct(mo.R * (obs.d_hat_m * mo.t_over_d));  // eq. (12)

    DepthsOf<Cols> Z = obs.z_hat_m;
    if (jv_from_homography_)
      for (int i = 0; i < Z.size(); ++i) {
        const Eigen::Vector3d ms = xy_goal_.col(i).homogeneous();
        Z(i) = obs.d_hat_m * H.row(2).dot(ms) / mo.n.dot(ms);
      }
    if (!(Z.array() > 0).all() || !Z.allFinite()) return CommandStatus::kNumerical;
    const StackedInteractionOf<Cols> L = stacked_interaction(xy, Z);
    const Columns3 Jv = L.template leftCols<3>(), Jw = L.template rightCols<3>();
    const StackedErrorOf<Cols> e = stacked_error(xy, xy_goal_);
    const Eigen::Vector3d w_e = pinv_solve<Rows, 3>(Jw, e);
    const StackedErrorOf<Cols> Jv_v = Jv * out->v;
    const Eigen::Vector3d w_v = pinv_solve<Rows, 3>(Jw, Jv_v);
    out->w = -gains_.tail<3>().cwiseProduct(w_e) - w_v;  // eq. (13)
    return out->finite() ? CommandStatus::kOk : CommandStatus::kNumerical;
  }

 private:
  bool jv_from_homography_;
};

}  // namespace

std::unique_ptr<Controller> make_kd(const ControllerOptions& o) {
  HomographyTracker t;
  if (!make_homography_tracker(o, &t)) return nullptr;
  return std::make_unique<PointCountDispatch<Kd>>(o, t);
}

}  // namespace vs
