// The homography study: how well each estimation method recovers the true motion from the
// target's noisy points (the paper's four, or any planar target of up to 64: scene/target.h),
// pose by pose, noise level by noise level.
//
// For each pose (camera pose in the goal frame), sigma and trial, the true current features
// get Gaussian pixel noise (PixelNoise, standard deviation sigma_px on u and v), the goal
// features stay exact (as the controllers see them), and each method estimates H, decomposes
// it and selects a solution as a first iteration would (decompose.h, `first_normal`). Every
// method sees the same noise (common random numbers): the noise seed depends on (seed, pose
// index, sigma index, trial) only.
#pragma once

#include <atomic>

#include <cstdint>
#include <string>
#include <vector>

#include "camera/pinhole.h"
#include "geometry/pose.h"
#include "homography/decompose.h"
#include "homography/estimate.h"
#include "scene/target.h"

namespace vs {

struct HomographyStudyPose {
  std::string task;      // task name, for the rows
  double magnitude = 0;  // task magnitude (deg or m), for the rows
  Pose T_goal_cam;       // the camera pose in the goal frame
};

struct HomographyStudyConfig {
  std::vector<HomographyStudyPose> poses;
  std::vector<double> sigmas_px;  // pixel noise standard deviations
  int trials = 100;
  std::uint64_t seed = 2003;
  std::vector<HomographyMethod> methods = homography_methods();
  Target target;  // planar (the true n and d are its plane's)
  Intrinsics intrinsics;
  FirstNormal first_normal = FirstNormal::kGoalAxis;
  // Checked before every trial: once set, the study returns what it has (the caller, told by
  // the flag, discards it). Null: runs to the end.
  const std::atomic<bool>* stop = nullptr;
};

// One estimation call. Errors are NaN when `failed` (no H, no decomposition, or no visible
// solution).
struct HomographyStudyRow {
  HomographyMethod method = HomographyMethod::kLinear;
  std::string task;
  double magnitude = 0;
  double sigma_px = 0;
  int trial = 0;
  double rotation_error_deg = 0;     // angle of R_est R_true^T
  // Angle between estimated and true t/d (deg); NaN when the true translation is zero (tasks
  // 1 and 3), where only translation_error means something.
  double translation_direction_error_deg = 0;
  double translation_error = 0;      // |t/d_est - t/d_true| (fraction of the goal distance d*)
  double normal_error_deg = 0;       // angle between estimated and true plane normal; NaN
                                     // when the true translation is zero (n unobservable)
  double transfer_error_px = 0;      // symmetric transfer error on the measured (noisy) points
  double true_transfer_error_px = 0; // same, against the exact (noise-free) current points
  bool failed = false;
  double time_us = 0;                // estimate + decompose + select, wall time of this call
};

// Runs the study; rows ordered by pose, sigma, trial, method. Pure but for time_us.
std::vector<HomographyStudyRow> run_homography_study(const HomographyStudyConfig& config);

}  // namespace vs
