// Depth estimates (section 3.3): what the controller is told about the depth of each point and
// about the plane distance, for each depth mode. This file is the one place that builds them;
// what each law does with them is in the law's file and in docs/SIMULATION.md ("Depth
// estimates"), which has the table below with the sentences of the paper that decide it.
//
// Notation: Z_i the current depth of point i, Z*_i its depth at the goal, Z0_i at the initial
// pose; d* the distance from the goal camera to the target plane, d0 from the initial camera.
//
//   mode      z_hat_m (per point)   d_hat_m (estimate of d*)
//   true      Z_i  (exact, current) d*  (exact)
//   goal      Z*_i (constant)       d*  (constant, exact)
//   initial   Z0_i (constant)       d0  (constant)
//
// z_hat_m is the Z of eq. (6) wherever a law evaluates the interaction matrix: IBVS (eq. 7),
// KD's J_v (eq. 13), PC&SH's J_xy and J_z (eq. 17). d_hat_m is the d^ that scales the
// homography's t/d*: HVS (T = d^ t, sec. 2.2), KD (eq. 12), 2.5D (d^* of eq. 11). The homography
// gives t/d* with d* the distance of the goal view (eq. 2 with f = H f*; KD's d^ is "an estimate
// of the distance from the camera goal position to the plane"), so its exact value, the true
// mode's, is d*: true and goal give the homography laws the same d^. 2.5D also reads `mode`: in a
// constant mode it replaces eq. (11)'s d^* rho (the depth of its reference point) by the constant
// z_hat_m of that point (option `constant_depth`, two_half_d.cpp).
#pragma once

#include <string>

#include "camera/features.h"

namespace vs {

enum class DepthMode {
  kTrue,     // exact depth of each point at each iteration; d^ = d*
  kGoal,     // constant goal depth Z* of each point; d^ = d*
  kInitial,  // constant depth of each point at the initial pose; d^ = d0 (initial plane distance)
};

// The mode's name in results: the depth column of episodes.csv and summary.csv, trajectory file
// names, telemetry: true_depth, goal_depth, initial_depth. Not the spec's bare words (true |
// goal | initial, core/spec/spec_yaml.cpp): CSV readers (pandas, R, spreadsheets) take a column
// whose only value is `true` for booleans, and these names read as strings everywhere.
const char* depth_name(DepthMode m);
bool parse_depth_mode(const std::string& s, DepthMode* out);  // a depth_name

// The estimates of one mode for one episode. Built once at the initial pose; estimate() gives
// those of one iteration from the exact current depths (which only the true mode uses).
class DepthEstimate {
 public:
  // One depth per point of the target (any N), in its point order.
  DepthEstimate(DepthMode mode, const DepthsN& z_goal_m, double d_goal_m,
                const DepthsN& z_initial_m, double d_initial_m);

  DepthMode mode() const { return mode_; }
  // z_cam_m: the exact depth of each point in the current camera frame.
  DepthsN z_hat_m(const DepthsN& z_cam_m) const;
  double d_hat_m() const { return mode_ == DepthMode::kInitial ? d_initial_m_ : d_goal_m_; }

 private:
  DepthMode mode_;
  DepthsN z_goal_m_, z_initial_m_;
  double d_goal_m_, d_initial_m_;
};

}  // namespace vs
