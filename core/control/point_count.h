// A law written once for both column counts of camera/features.h: the paper's four points with
// fixed-size types (Cols = kNumPoints) and N points at run time (Cols = Eigen::Dynamic). The
// controller holds the law for each and runs the one for the goal's number of points, chosen
// at reset, so that the paper's target keeps the fixed-size arithmetic (the same digits, at the
// speed of fixed sizes) and any other target runs the same equations on N points.
//
// Law<Cols> has a constructor, reset(const Goal&) and
// command(const Observation&, const Goal&, Twist*), as Controller has.
#pragma once

#include <Eigen/Core>

#include "camera/features.h"
#include "control/controller.h"

namespace vs {

template <template <int> class Law>
class PointCountDispatch final : public Controller {
 public:
  template <class... Args>
  explicit PointCountDispatch(const Args&... args) : four_(args...), any_(args...) {}

  void reset(const Goal& goal) override {
    num_points_ = static_cast<int>(goal.px.cols());
    if (num_points_ == kNumPoints)
      four_.reset(goal);
    else
      any_.reset(goal);
  }

  CommandStatus command(const Observation& obs, const Goal& goal, Twist* out) override {
    // The fixed-size law reads exactly four columns: an observation of another size is not one
    // of this goal's.
    if (obs.px.cols() != num_points_ || obs.z_hat_m.size() != num_points_)
      return CommandStatus::kNumerical;
    return num_points_ == kNumPoints ? four_.command(obs, goal, out) : any_.command(obs, goal, out);
  }

 private:
  Law<kNumPoints> four_;
  Law<Eigen::Dynamic> any_;
  int num_points_ = kNumPoints;
};

}  // namespace vs
