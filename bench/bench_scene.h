// The scene the per-iteration benchmarks measure on: the paper's target seen from task 4
// (feature rotation 40 deg) through the default intrinsics, with 0.5 px of Gaussian pixel
// noise (seed 7) on the current image. One set-up for every benchmark of one control
// iteration (controllers, least squares, Python laws), so their numbers are of the same system.
#pragma once

#include <Eigen/Core>

#include "camera/pinhole.h"
#include "camera/pixel_noise.h"
#include "scene/target.h"
#include "scene/task.h"

namespace vs::bench {

struct BenchScene {
  Features goal_px, px;                              // goal and current image, pixels
  Eigen::Matrix<double, 2, kNumPoints> goal_xy, xy;  // the same, normalized coordinates
  Depths z_goal_m;  // the points' depths in the goal camera
  Depths z_m;       // the points' depths in the current camera (true depths)
  double distance_goal_m = 0;  // the target plane's distance from the goal camera

  BenchScene() {
    const Intrinsics K;
    const Target target;
    Task task;
    task.kind = TaskKind::kFeatureRotation;
    const Pose T = initial_camera_pose(task, 40, target);
    const Points3 P = target.points_goal(), Pc = points_in_camera(P, T);
    for (int i = 0; i < kNumPoints; ++i) {
      goal_px.col(i) = K.project(P.col(i));
      px.col(i) = K.project(Pc.col(i));
    }
    PixelNoise noise(0.5, 7);
    noise.apply(px);
    for (int i = 0; i < kNumPoints; ++i) {
      goal_xy.col(i) = K.normalize(goal_px.col(i));
      xy.col(i) = K.normalize(px.col(i));
    }
    z_goal_m = P.row(2).transpose();
    z_m = Pc.row(2).transpose();
    distance_goal_m = target.distance_goal_m();
  }
};

}  // namespace vs::bench
