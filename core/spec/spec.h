// The typed spec: what `vsrun spec.yaml` runs. Plain data with the paper's defaults; the one
// place that maps it to and from YAML (with each field's check) is spec/spec_yaml.{h,cpp}.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "camera/rendered_camera.h"
#include "control/depth_estimate.h"
#include "control/law_options.h"
#include "episode/halt_rules.h"
#include "plant/puma560_plant.h"
#include "scene/target.h"
#include "scene/task.h"
#include "spec/expectation.h"

namespace vs::spec {

// A grid axis, written in YAML as a scalar, a list, or {from, to, step} (inclusive of `to`
// when it lies on the grid within 1e-9 of a step). Always non-empty once parsed.
struct Grid {
  std::vector<double> values;
};

// Brown-Conrady lens distortion in OpenCV's order and meaning (camera/lens.h); all zero: none.
struct DistortionSpec {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  // dimensionless, on normalized coordinates
};

struct CameraSpec {
  double focal_length_m = 0.0078;             // section 3.4
  double pixel_size_m = 1e-5;                 // square pixels
  std::array<double, 2> principal_point_px = {0.0, 0.0};
  std::array<int, 2> image_size_px = {0, 0};  // {0, 0}: the paper's infinite image plane
  DistortionSpec distortion;                  // the paper's camera has none
  bool undistort = true;  // controllers get undistorted features (false: the image pixels)
  double focal_px() const { return focal_length_m / pixel_size_m; }
};

// target.square: an n x n grid on the square of half side half_size_m.
struct TargetGridSpec {
  double half_size_m = 0.1;
  int n_per_side = 3;
};
// target.circle: n points evenly on a circle.
struct TargetCircleSpec {
  double radius_m = 0.1;
  int n = 8;
};
// Which points the target has: the paper's square (no key), or the one of target.square,
// target.circle, target.points the spec gives (set by validation).
enum class TargetShape { kPaperSquare, kGrid, kCircle, kPoints };

struct TargetSpec {
  // The defaults are the scene's (scene/target.h; docs/SIMULATION.md on the paper's 0.1 m).
  double half_size_m = Target{}.half_size_m;  // corners at +-half_size_m
  double depth_m = Target{}.depth_m;          // distance of the target frame from the goal camera
  TargetShape shape = TargetShape::kPaperSquare;
  TargetGridSpec square;
  TargetCircleSpec circle;
  std::vector<std::array<double, 3>> points;  // target frame, metres
};

// A rigid transform as written in a spec: translation (m) and rotation as theta*u (degrees).
struct RigidSpec {
  std::array<double, 3> translation_m = {0, 0, 0};
  std::array<double, 3> theta_u_deg = {0, 0, 0};
};

// A magnitude distribution of task.distribution (scene/task.h MagnitudeDistribution).
struct MagnitudeDistributionSpec {
  std::string kind = "uniform";  // uniform | normal
  double min = 0, max = 0;       // uniform
  double mean = 0, sigma = 0;    // normal
};

// task.distribution of kind random_pose: translation magnitude in metres, rotation angle in
// degrees (uniformly random direction and axis).
struct PoseDistributionSpec {
  MagnitudeDistributionSpec translation_m;
  MagnitudeDistributionSpec rotation_deg;
};

struct TaskSpec {
  TaskKind kind = TaskKind::kOpticalAxisRotation;
  Grid magnitudes;                  // degrees or metres (see TaskKind); required
  char feature_axis = 'y';          // feature_rotation: in-plane axis 'x' or 'y'
  std::array<double, 3> pose_translation_m = {0, 0, 0};  // pose: initial camera translation
  std::array<double, 3> pose_theta_u_deg = {0, 0, 0};    // pose: initial camera rotation
  std::vector<RigidSpec> poses;       // poses: initial camera poses T_goal_cam (magnitude = index)
  int count = 0;                      // random_pose: number of poses drawn (magnitude = index)
  PoseDistributionSpec distribution;  // random_pose
};

// Pixel noise (camera/pixel_noise.h): kind gaussian (the paper's), uniform_quantization or
// gaussian_with_outliers; the kind's own keys are used only with that kind.
struct NoiseSpec {
  std::string kind = "gaussian";
  Grid sigma_px{{0.0}};  // pixel noise standard deviation(s)
  int trials = 1;        // Monte Carlo trials per grid cell (paper: 100)
  double quantization_px = 1.0;       // uniform_quantization: grid step
  double outlier_probability = 0.01;  // gaussian_with_outliers: per point and frame
  double outlier_px = 20.0;           // gaussian_with_outliers: offset half-width on u and v
};

struct GainsSpec {
  // auto (default): tune each DOF of each controller by simulation (section 3.4).
  bool automatic = true;
  int auto_iterations = 30;            // each DOF alone zeroes its error in this many iterations
  // Size of the single-DOF displacement each DOF is tuned from: an error as large as a typical
  // error of the tests for that DOF, the middle of the paper's ranges (task 2: |tz| up to 1 m;
  // tasks 3 and 4: 10-80 deg). docs/SIMULATION.md ("Which default, and why") has the argument
  // and the measured sensitivity.
  double auto_translation_m = 0.5;
  double auto_rotation_deg = 45.0;
  // Explicit 6-vectors (Tx, Ty, Tz, wx, wy, wz) per controller (entry) name; these override auto.
  std::map<std::string, std::array<double, 6>> explicit_gains;
};

// The built-in laws' options as the spec writes them (`options:`, and an entry's own
// `options:`): each law's struct with its defaults and IsValid is in control/law_options.h.
using ControllerSpec = LawOptions;

// One entry of `controllers:`. Written as a registered law's name ("ibvs": name and law
// alike) or as a map {name, law, options} (a variant of a built-in law), {name, plugin,
// options} (a law built outside vsbench) or {name, python, options} (a class in Python;
// docs/EXTENDING.md). The name is what episodes.csv,
// summary.csv, figures, expectations, record selectors, gains, telemetry and --set see.
struct ControllerEntry {
  enum class Kind { kLaw, kPlugin, kPython };
  ControllerEntry() = default;
  // A registered law by its name (`controllers: [ibvs]`).
  ControllerEntry(const char* registered) : name(registered), law(registered) {}
  ControllerEntry(const std::string& registered) : name(registered), law(registered) {}

  std::string name;   // unique in the spec, [A-Za-z0-9_.-]+
  Kind kind = Kind::kLaw;
  std::string law;     // kLaw: a registered law (control/registry.cpp)
  std::string plugin;  // kPlugin: the shared library's path as written (relative: to the spec)
  // kLaw: the spec-wide `options:` with this entry's own applied; `own_options` are the keys
  // the entry gives itself (the only ones the resolved spec writes back).
  ControllerSpec options;
  std::vector<std::string> own_options;
  std::map<std::string, double> params;  // kPlugin: the entry's `options:`, numbers by key
  // kPython: "path/to/file.py:Class" (relative: to the spec) or "package.module:Class", as
  // written; its `options:` as JSON text (any YAML values), handed to the class as a dict.
  std::string python;
  std::string python_options = "{}";
  // Where the entry is written, for errors found when its law is loaded (spec_yaml.h).
  std::string source_file;
  int source_line = 0, source_column = 0;

  // A plain registered name, written back as just that name.
  bool is_plain() const { return kind == Kind::kLaw && name == law && own_options.empty(); }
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

// What the controller is told about the camera (every plant) and the work cell's hand-eye
// transform (puma560 only: the kinematic plant's reader does not know the key), relative to
// the truth (the paper's coarse calibration, section 3.5). Zero / one: a perfectly calibrated
// camera.
struct CalibrationErrorSpec {
  // Believed hand-eye = true hand-eye * this transform: the believed camera frame expressed in
  // the true camera frame (translation in m along the camera axes, rotation theta*u in deg).
  RigidSpec hand_eye;
  double focal_scale = 1.0;                              // believed focal length / true
  std::array<double, 2> principal_point_px = {0.0, 0.0};  // believed - true principal point
};

// plant.kind: kinematic. The camera moves by the exponential map of the twist; no settings of
// its own.
struct KinematicPlantSpec {};

// plant.kind: puma560. The work cell of section 3.5 (docs/ARM.md). The arm's and the rendered
// camera's own config structs are read and written directly (each default exists once, in
// Puma560Config and RenderConfig); the arm's goal joints and hand-eye are kept as the spec
// writes them (degrees, theta*u) and converted by sweep/plant_factory.h.
struct Puma560PlantSpec {
  // Every setting but q_goal_rad and the two hand-eye poses, which the two below give.
  Puma560Config arm;
  std::array<double, 6> goal_joints_deg = Puma560Config::kGoalJointsDeg;
  RigidSpec hand_eye{Puma560Config::kHandEyeTranslationM,
                     Puma560Config::kHandEyeThetaUDeg};  // true T_flange_cam
  RenderConfig camera;  // dot_radius_m and noise_sigma_grey (plant.sensor_noise_grey)
};

// The plant, chosen by its YAML key `kind:`. A key of the other kind is a spec error.
struct PlantSpec {
  std::variant<KinematicPlantSpec, Puma560PlantSpec> kind;
  CalibrationErrorSpec calibration_error;  // every plant; hand_eye on puma560 only

  const Puma560PlantSpec* puma560() const { return std::get_if<Puma560PlantSpec>(&kind); }
  Puma560PlantSpec* puma560() { return std::get_if<Puma560PlantSpec>(&kind); }
  bool is_puma560() const { return puma560() != nullptr; }
  const char* kind_name() const { return is_puma560() ? "puma560" : "kinematic"; }
};

// The LCM URL telemetry uses unless the spec (telemetry.url) or vsrun --lcm-url names another:
// LCM's default multicast group and port, with ttl=0 so that nothing leaves the host.
inline constexpr const char* kDefaultTelemetryUrl = "udpm://239.255.76.67:7667?ttl=0";

struct TelemetrySpec {
  bool enabled = true;
  std::string url = kDefaultTelemetryUrl;
  std::string channel_prefix = "";  // channels are <prefix>VS_STATE, ...
  std::string state = "recorded";   // which episodes stream VS_STATE: recorded | every_n | none
  int every_n = 1000;
  double max_state_rate_hz = 200.0;
};

// study: servo (the default): the servo loop run over the grid of controllers, magnitudes,
// depth modes, noise levels and trials. Its own keys: the laws and how they run, where they
// run, what is recorded, streamed and expected of the results.
struct ServoStudySpec {
  static constexpr const char* kKind = "servo";
  std::vector<ControllerEntry> controllers;  // required, non-empty, names unique
  std::vector<DepthMode> depth = {DepthMode::kTrue};
  GainsSpec gains;
  ControllerSpec options;
  HaltRules halt;
  std::vector<EpisodeSelector> record;
  PlantSpec plant;
  TelemetrySpec telemetry;
  std::vector<Expectation> expect;  // what the results must show (spec/expectation.h)

  std::vector<std::string> controller_names() const {  // the entries' names, in spec order
    std::vector<std::string> n;
    for (const ControllerEntry& c : controllers) n.push_back(c.name);
    return n;
  }
};

// The homography study's `options:`: how a first iteration selects among the decomposition's
// solutions (it runs every homography method, so the laws' other options have no meaning here).
struct HomographyStudyOptions {
  std::string first_normal = HomographyOptions().first_normal;  // HomographyOptions::first_normals()
};

// study: homography (homography/study.h): each homography method's estimate of the camera
// motion from the target's noisy points, against the truth; no controllers, no servo loop.
struct HomographyStudySpec {
  static constexpr const char* kKind = "homography";
  HomographyStudyOptions options;
};

// The study, chosen by its YAML key `study:`. A key of the other study is a spec error.
using StudySpec = std::variant<ServoStudySpec, HomographyStudySpec>;

// What every study has (the run's identity, the camera, the target, the task and the pixel
// noise), and the study's own keys.
struct Spec {
  std::string name;         // results/<name>/; required, [A-Za-z0-9_.-]+
  std::string description;
  std::string paper;        // section back-reference, e.g. "4.1"
  std::uint64_t seed = 2003;
  CameraSpec camera;
  TargetSpec target;
  TaskSpec task;
  NoiseSpec noise;
  StudySpec study;  // default: servo

  // The study's own keys. servo() and homography() throw std::bad_variant_access on a spec of
  // the other study: code that takes either asks is_servo() first.
  bool is_servo() const { return std::holds_alternative<ServoStudySpec>(study); }
  bool is_homography() const { return std::holds_alternative<HomographyStudySpec>(study); }
  ServoStudySpec& servo() { return std::get<ServoStudySpec>(study); }
  const ServoStudySpec& servo() const { return std::get<ServoStudySpec>(study); }
  HomographyStudySpec& homography() { return std::get<HomographyStudySpec>(study); }
  const HomographyStudySpec& homography() const { return std::get<HomographyStudySpec>(study); }
  // The study's word in a spec: servo | homography.
  const char* study_kind() const {
    return std::visit([](const auto& st) { return st.kKind; }, study);
  }
};

}  // namespace vs::spec
