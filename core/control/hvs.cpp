// Homographic visual servoing (HVS), section 2.2: position-based servoing with the pose taken
// from the homography (eqs. 1-4), estimated from all N points of a planar target.
//
// The decomposition (homography/decompose.h) gives R = R_cur_goal and t/d*, the current
// camera centre in the goal frame over the goal plane distance. Eq. (4) with the goal as the
// origin: P = [T, theta u] with T = d^ t, d^ = Observation::d_hat_m, "an estimate of d" where d
// in eq. (2) belongs to the goal view: d* in the true and goal modes, d0 in the initial mode
// (control/depth_estimate.h).
// The twist is in the current camera frame, so:
//   v = -Gamma_v (R T)              camera-frame velocity whose goal-frame image is
//                                   R^T v = -Gamma_v T: the camera centre moves on a straight
//                                   line to the goal (for equal translation gains);
//   w = -Gamma_w theta_u(R^T)       R^T = R_goal_cur; d/dt theta u = L_w w with
//                                   L_w theta u = theta u, so theta u decays geometrically.
// The paper extracts roll/pitch/yaw from R ("any method of representing the rotation matrix in
// three variables is allowable"); vsbench uses theta u, the representation the paper names as
// traditional, which has no singularity below 180 deg and takes the short way round (task 1
// at 210 deg rotates back by 150 deg).
#include <memory>

#include "control/controller.h"
#include "control/homography_features.h"
#include "control/point_count.h"
#include "geometry/pose.h"

namespace vs {
namespace {

template <int Cols>
class Hvs final : public PlanarLaw<Cols> {
 public:
  Hvs(const ControllerOptions& o, const HomographyTracker& tracker) : PlanarLaw<Cols>(o, tracker) {}

  CommandStatus command(const Observation& obs, const Goal&, Twist* out) {
    const Gains& gains_ = this->gains_;
    NormalizedPointsOf<Cols> xy;
    Eigen::Matrix3d H;
    PlanarMotion m;
    if (!this->measure(obs, &xy, &H, &m)) return CommandStatus::kNumerical;
    const Eigen::Vector3d T = obs.d_hat_m * m.t_over_d;  // goal frame, metres (eq. 4)
    out->v = -gains_.head<3>().cwiseProduct(m.R * T);
    out->w = -gains_.tail<3>().cwiseProduct(theta_u(m.R.transpose()));
    return out->finite() ? CommandStatus::kOk : CommandStatus::kNumerical;
  }
};

}  // namespace

std::unique_ptr<Controller> make_hvs(const ControllerOptions& o) {
  HomographyTracker t;
  if (!make_homography_tracker(o, &t)) return nullptr;
  return std::make_unique<PointCountDispatch<Hvs>>(o, t);
}

}  // namespace vs
