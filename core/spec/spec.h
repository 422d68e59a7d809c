// The typed spec: what `vsrun spec.yaml` runs. Plain data with the paper's defaults; the one
// place that maps it to and from YAML (with each field's check) is spec/spec_yaml.{h,cpp}.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "control/depth_estimate.h"
#include "episode/halt_rules.h"
#include "scene/task.h"
#include "spec/expectation.h"

namespace vs::spec {

// A grid axis, written in YAML as a scalar, a list, or {from, to, step} (inclusive of `to`
// when it lies on the grid within 1e-9 of a step). Always non-empty once parsed.
struct Grid {
  std::vector<double> values;
};

struct CameraSpec {
  double focal_length_m = 0.0078;             // section 3.4
  double pixel_size_m = 1e-5;                 // square pixels
  std::array<double, 2> principal_point_px = {0.0, 0.0};
  std::array<int, 2> image_size_px = {0, 0};  // {0, 0}: the paper's infinite image plane
  double focal_px() const { return focal_length_m / pixel_size_m; }
};

struct TargetSpec {
  double half_size_m = 0.1;  // corners at +-half_size_m (see DESIGN.md on the paper's 0.1 m)
  double depth_m = 1.4;      // plane distance from the goal camera
};

struct TaskSpec {
  TaskKind kind = TaskKind::kOpticalAxisRotation;
  Grid magnitudes;                  // degrees or metres (see TaskKind); required
  char feature_axis = 'y';          // feature_rotation: in-plane axis 'x' or 'y'
  std::array<double, 3> pose_translation_m = {0, 0, 0};  // pose: initial camera translation
  std::array<double, 3> pose_theta_u_deg = {0, 0, 0};    // pose: initial camera rotation
};

struct NoiseSpec {
  Grid sigma_px{{0.0}};  // pixel noise standard deviation(s)
  int trials = 1;        // Monte Carlo trials per grid cell (paper: 100)
};

struct GainsSpec {
  // auto (default): tune each DOF of each controller by simulation (section 3.4).
  bool automatic = true;
  int auto_iterations = 30;            // each DOF alone zeroes its error in this many iterations
  double auto_translation_m = 0.1;     // size of the single-DOF displacement used for tuning
  double auto_rotation_deg = 10.0;
  // Explicit 6-vectors (Tx, Ty, Tz, wx, wy, wz) per controller name; these override auto.
  std::map<std::string, std::array<double, 6>> explicit_gains;
};

struct ControllerSpec {
  std::string interaction = "current";   // ibvs: current | desired | mean
  std::string homography = "linear";     // linear | refined | opencv
  std::string first_normal = "goal_axis";  // goal_axis | goal_normal
  int reference_point = 0;               // 2.5d
  std::array<int, 2> angle_points = {0, 1};  // pcsh
};

// Selects episodes whose trajectories are written (and streamed per iteration). Each field
// left empty matches everything.
struct EpisodeSelector {
  std::vector<std::string> controller;
  std::vector<double> magnitude;
  std::vector<DepthMode> depth;
  std::vector<double> sigma_px;
  std::vector<int> trial;  // default {0} in a record entry
};

struct PlantSpec {
  std::string kind = "kinematic";  // kinematic | puma560
};

struct TelemetrySpec {
  bool enabled = true;
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  std::string channel_prefix = "";  // channels are <prefix>VS_STATE, ...
  std::string state = "recorded";   // which episodes stream VS_STATE: recorded | every_n | none
  int every_n = 1000;
  double max_state_rate_hz = 200.0;
};

struct Spec {
  std::string name;         // results/<name>/; required, [A-Za-z0-9_.-]+
  std::string description;
  std::string paper;        // section back-reference, e.g. "4.1"
  std::string study = "servo";  // servo | homography
  std::uint64_t seed = 2003;
  CameraSpec camera;
  TargetSpec target;
  TaskSpec task;
  std::vector<std::string> controllers;  // registry names; required, non-empty
  std::vector<DepthMode> depth = {DepthMode::kTrue};
  NoiseSpec noise;
  GainsSpec gains;
  ControllerSpec options;
  HaltRules halt;
  std::vector<EpisodeSelector> record;
  PlantSpec plant;
  TelemetrySpec telemetry;
  std::vector<Expectation> expect;  // what the results must show (spec/expectation.h)
};

}  // namespace vs::spec
