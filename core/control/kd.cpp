// The method of Deguchi (KD), section 2.5, eqs. (12)-(13).
//
// Translation from the homography (eq. 12): T = d^ t, t = t/d* the current camera centre in the
// goal frame (homography/decompose.h), d^ = Observation::d_hat_m (the estimate of d*), turned
// into the camera frame as in HVS:
//   v = -Gamma_v (R T),   R = R_cur_goal.
// Rotation from the image (eq. 13): the rotation that makes the features move as -Gamma e once
// the feature motion caused by v is accounted for,
//   w = -Gamma_w (J_w^+ e) - J_w^+ (J_v v),       e = s - s* (normalized, 8-vector),
// J_v, J_w the translational and rotational columns of the stacked interaction matrix (6). The
// depths in J_v are those of eq. (10)'s model, Z_i = d^ rho_i / (n^T m*_i) with
// rho_i = (H m*_i)_z from the Euclidean homography: "continuous depth estimation is no longer
// required since d^ is a constant" (2.5). As v is also proportional to d^, d^ cancels in J_v v:
// KD's rotation does not depend on the depth estimate at all, only its translation speed does.
#include <cmath>
#include <memory>

#include "control/controller.h"
#include "control/homography_features.h"
#include "control/interaction_matrix.h"
#include "control/least_squares.h"
#include "geometry/pose.h"

namespace vs {
namespace {

class Kd final : public PlanarController {
 public:
  Kd(const ControllerOptions& o, const HomographyTracker& tracker)
      : PlanarController(o, tracker) {}

  CommandStatus command(const Observation& obs, const Goal&, Twist* out) override {
    NormalizedPoints xy;
    Eigen::Matrix3d H;
    PlanarMotion mo;
    if (!measure(obs, &xy, &H, &mo)) return CommandStatus::kNumerical;

    out->v = -gains_.head<3>().cwiseProduct(mo.R * (obs.d_hat_m * mo.t_over_d));  // eq. (12)

    Depths Z;
    for (int i = 0; i < kNumPoints; ++i) {
      const Eigen::Vector3d ms = xy_goal_.col(i).homogeneous();
      Z(i) = obs.d_hat_m * H.row(2).dot(ms) / mo.n.dot(ms);
    }
    if (!(Z.array() > 0).all() || !Z.allFinite()) return CommandStatus::kNumerical;
    const StackedInteraction L = stacked_interaction(xy, Z);
    const Eigen::Matrix<double, 2 * kNumPoints, 3> Jv = L.leftCols<3>(), Jw = L.rightCols<3>();
    const StackedError e = stacked_error(xy, xy_goal_);
    const Eigen::Vector3d w_e = pinv_solve<2 * kNumPoints, 3>(Jw, e);
    const StackedError Jv_v = Jv * out->v;
    const Eigen::Vector3d w_v = pinv_solve<2 * kNumPoints, 3>(Jw, Jv_v);
    out->w = -gains_.tail<3>().cwiseProduct(w_e) - w_v;  // eq. (13)
    return out->finite() ? CommandStatus::kOk : CommandStatus::kNumerical;
  }
};

}  // namespace

std::unique_ptr<Controller> make_kd(const ControllerOptions& o) {
  HomographyTracker t;
  if (!make_homography_tracker(o, &t)) return nullptr;
  return std::make_unique<Kd>(o, t);
}

}  // namespace vs
