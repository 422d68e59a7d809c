// A recorded trajectory: what an episode looked like at each iteration, as trajectories/*.csv
// holds it (results/tables.h writes it; the sweep's recorder fills it).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "camera/features.h"
#include "geometry/twist.h"
#include "plant/plant.h"

namespace vs {

// One iteration of a recorded trajectory.
struct TrajectoryRow {
  int iteration;
  double mean_error_px;
  FeaturesN measured_px;        // one column per point of the target
  FeaturesN goal_px;
  Twist twist;                  // commanded at this iteration (camera frame)
  Eigen::Vector3d position_m;   // camera position in the goal frame
  Eigen::Vector3d theta_u_rad;  // camera orientation in the goal frame
  int num_joints;
  JointVector joints_rad;
};
using Trajectory = std::vector<TrajectoryRow>;

}  // namespace vs
