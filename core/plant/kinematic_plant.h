// The paper's simulated camera: a free-flying camera that moves exactly by exp(twist) per
// iteration (section 3.4 simulations).
#pragma once

#include "plant/plant.h"

namespace vs {

class KinematicPlant final : public Plant {
 public:
  StepStatus reset(const Pose& T_goal_cam) override {
    T_goal_cam_ = T_goal_cam;
    return StepStatus::kOk;
  }
  Pose camera() const override { return T_goal_cam_; }
  // Body-frame update: T <- T * exp([v, w]).
  StepStatus apply(const Twist& twist) override {
    T_goal_cam_ = T_goal_cam_ * se3_exp(twist.v, twist.w);
    return T_goal_cam_.R.allFinite() && T_goal_cam_.t.allFinite() ? StepStatus::kOk
                                                                 : StepStatus::kNumerical;
  }

 private:
  Pose T_goal_cam_;
};

}  // namespace vs
