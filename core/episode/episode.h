// One episode: a controller servoing from one initial pose to the goal, and its result.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "camera/sensor.h"
#include "control/controller.h"
#include "control/depth_estimate.h"
#include "episode/halt_rules.h"
#include "episode/metrics.h"
#include "episode/outcome.h"
#include "plant/plant.h"
#include "scene/target.h"

namespace vs {

// What to run. Identification fields (controller name, task, magnitude, ...) are carried for
// observers and results; the loop itself uses the pose, depth mode and seed.
struct Episode {
  std::int64_t id = 0;        // index in the sweep
  std::string controller;     // registry name
  std::string task;           // task kind name
  double magnitude = 0;       // degrees or metres (see TaskKind)
  DepthMode depth = DepthMode::kTrue;
  double sigma_px = 0;        // pixel noise standard deviation
  int trial = 0;
  std::uint64_t seed = 0;     // noise seed (independent of the controller)
  Pose T_goal_cam_initial;    // initial camera pose in the goal frame
  bool record = false;        // observers may keep this episode's trajectory
  // >= 0: not a grid episode but one of the gain tuning's, of this DOF alone (0..5: Tx, Ty, Tz,
  // wx, wy, wz; sweep/gain_tuning.h); the identification fields above are then unset.
  int tuning_dof = -1;
};

// The scene and rules an episode runs in, shared by the episodes of a sweep.
struct EpisodeSetup {
  Target target;
  HaltRules halt;
  // Checked once an iteration: when set (by whoever runs the episode, e.g. on SIGINT), the
  // episode stops at once and its result means nothing; the caller discards it.
  const std::atomic<bool>* cancel = nullptr;
};

// What observers see at each iteration (after measuring, before commanding). The features have
// one column per point of the target (the paper's 4, or N), in its point order.
struct IterationState {
  const Episode* episode;
  int iteration;              // 0 = initial pose
  FeaturesN measured_px;      // what the controller saw
  FeaturesN true_px;          // exact projection
  FeaturesN goal_px;
  double mean_error_px;       // of measured features
  Twist twist;                // commanded this iteration (zero on the final iteration)
  Pose T_goal_cam;            // true camera pose in the goal frame
  int num_joints;
  JointVector joints_rad;
};

// How the episode ended, and one field per metric of episode/metrics.csv (iterations,
// final_error_px, max_feature_radius_px, max_camera_distance_m, max_camera_rotation_deg, wall_us,
// final_true_error_px, ...: the table says what each one is and how it is accumulated).
struct EpisodeResult {
  Outcome outcome = Outcome::kNumerical;
#define VS_METRIC(cxx_type, name, unit, accumulate, summary) cxx_type name = 0;
#include "episode/metric_table.inc"
#undef VS_METRIC
};

class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  virtual void on_start(const Episode&) {}
  virtual void on_iteration(const IterationState&) {}
  virtual void on_end(const Episode&, const EpisodeResult&) {}
};

// Runs the servo loop of section 3: measure, check the halting rules, command, move, on the
// target's N points (the paper's 4 with fixed-size types: camera/features.h).
// Never throws for numerical trouble: that is the outcome kNumerical.
EpisodeResult run_episode(const Episode& ep, const EpisodeSetup& setup, Controller& controller,
                          Plant& plant, FeatureSensor& sensor, EpisodeObserver* observer);

// The episode run_episode is running on the calling thread, nullptr outside one: what a law
// from outside the core names when it fails (cli/python_bridge/).
const Episode* episode_on_this_thread();

// The goal every episode of `setup` gives its controller: the target seen noise-free by
// `sensor`'s camera at the goal pose.
Goal episode_goal(const EpisodeSetup& setup, FeatureSensor& sensor);

}  // namespace vs
