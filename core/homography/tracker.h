// The homography pipeline a controller runs each iteration: estimate H (eq. 1), decompose it
// (eq. 2), and keep the solution whose plane normal is closest to the previous iteration's
// (first iteration: FirstNormal). Holds that previous normal; reset() clears it.
#pragma once

#include <Eigen/Core>

#include "homography/decompose.h"
#include "homography/estimate.h"

namespace vs {

class HomographyTracker {
 public:
  HomographyTracker() = default;
  HomographyTracker(HomographyMethod method, FirstNormal first,
                    HomographySolver solver = HomographySolver::kReference)
      : method_(method), first_(first), solver_(solver) {}

  // Start of an episode. `goal_normal` is n* in the goal frame (used with kGoalNormal).
  void reset(const Eigen::Vector3d& goal_normal) {
    n_prev_ = first_ == FirstNormal::kGoalNormal ? goal_normal.normalized()
                                                 : Eigen::Vector3d::UnitZ();
  }

  // goal, current: normalized image coordinates, one column per point. On kOk, *H is the
  // Euclidean homography (estimate.h) and *motion the chosen decomposition (decompose.h).
  // kDegenerate when estimation fails, the decomposition fails or no solution is visible;
  // the previous normal is then kept.
  HomographyStatus update(const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                          const Eigen::Ref<const Eigen::Matrix2Xd>& current, Eigen::Matrix3d* H,
                          PlanarMotion* motion);
  // The same, with `prepared` = prepare_homography_goal(goal) (estimate.h), which a law computes
  // once per goal instead of at every iteration.
  HomographyStatus update(const HomographyGoal& prepared,
                          const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                          const Eigen::Ref<const Eigen::Matrix2Xd>& current, Eigen::Matrix3d* H,
                          PlanarMotion* motion);

  const Eigen::Vector3d& previous_normal() const { return n_prev_; }
  HomographyMethod method() const { return method_; }

 private:
  HomographyMethod method_ = HomographyMethod::kLinear;
  FirstNormal first_ = FirstNormal::kGoalAxis;
  HomographySolver solver_ = HomographySolver::kReference;
  Eigen::Vector3d n_prev_ = Eigen::Vector3d::UnitZ();
};

}  // namespace vs
