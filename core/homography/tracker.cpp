#include "homography/tracker.h"

namespace vs {

HomographyStatus HomographyTracker::update(const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                                           const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                                           Eigen::Matrix3d* H, PlanarMotion* motion) {
  return update(prepare_homography_goal(goal), goal, current, H, motion);
}

HomographyStatus HomographyTracker::update(const HomographyGoal& prepared,
                                           const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                                           const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                                           Eigen::Matrix3d* H, PlanarMotion* motion) {
  if (estimate_homography(prepared, goal, current, method_, H, solver_) != HomographyStatus::kOk)
    return HomographyStatus::kDegenerate;
  HomographyDecomposition dec;
  if (!decompose_homography(*H, n_prev_, &dec, solver_)) return HomographyStatus::kDegenerate;
  const int k = select_solution(dec, goal, current, n_prev_);
  if (k < 0) return HomographyStatus::kDegenerate;
  *motion = dec.solutions[k];
  // A pure rotation says nothing about the plane: keep the previous normal.
  if (!dec.pure_rotation) n_prev_ = motion->n;
  return HomographyStatus::kOk;
}

}  // namespace vs
