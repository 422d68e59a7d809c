#include "spec/checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "camera/lens.h"
#include "camera/lens_check.h"
#include "camera/rendered_camera.h"
#include "control/controller.h"
#include "geometry/angles.h"
#include "plant/puma560_model.h"
#include "plant/puma560_plant.h"
#include "scene/target.h"
#include "scene/task.h"
#include "geometry/grid_value.h"

namespace vs::spec::detail {

namespace {

constexpr int kMaxEpisodes = 10000000;  // controllers x magnitudes x depth x sigma x trials
constexpr double kMaxRecordedRows = 2000000;
// How far, px, an undistorted image pixel may be from the pinhole projection (docs/SPEC.md
// says why: far below noise and the convergence threshold, far above a converged iteration).
constexpr double kMaxUndistortionErrorPx = 1e-3;
// How far, px, the farthest goal image point must be from the others' line (docs/SPEC.md).
constexpr double kMinGoalImageSpreadPx = 1.0;
// The work cell's physics steps per frame (docs/SPEC.md, Limits): what one frame may cost.
constexpr double kMaxPhysicsStepsPerFrame = 1e5;

bool on_grid(const std::vector<double>& sorted_grid, double v) {
  return on_sorted_grid(sorted_grid, v);
}

// Whether the spec has an error at or under `path` already: a check across fields that reads
// that key would only repeat it as another error (a typo in task.kind is not also "task.
// feature_axis is only used with kind: feature_rotation").
bool erred(const Context* ctx, const std::string& path) {
  return std::any_of(ctx->errors.begin(), ctx->errors.end(),
                     [&](const SpecError& e) { return path_within(e.key_path, path); });
}

template <class T> std::vector<T> sorted(std::vector<T> v) {
  std::sort(v.begin(), v.end());
  return v;
}

std::string grid_text(const std::vector<double>& grid) {
  std::string s;
  const size_t n = grid.size();
  for (size_t i = 0; i < n; ++i) {
    if (n > 8 && i == 4) {
      s += ", ...";
      i = n - 2;
      continue;
    }
    s += (i ? ", " : "") + format_number(grid[i]);
  }
  return s;
}

// The path of element k of a value-or-list field: "base[k]" when it was written as a list,
// "base" when it was a single value.
std::string elem_path(const Context* ctx, const std::string& base, size_t k) {
  return ctx->present(index(base, k)) ? index(base, k) : base;
}

// Section 3.5's set-up as the defaults of a work-cell spec: a 640x480 image centred on the
// optical axis, f = 1200 px (docs/ARM.md on the "1.2 mm" lens), the 5.08 cm square 0.60 m
// below the goal camera.
void apply_work_cell_defaults(const Context* ctx, Spec* s) {
  CameraSpec& c = s->camera;
  if (!ctx->present("camera.focal_length_m")) c.focal_length_m = 1200.0 * c.pixel_size_m;
  if (!ctx->present("camera.image_size_px")) c.image_size_px = {640, 480};
  if (!ctx->present("camera.principal_point_px") && c.image_size_px[0] > 0 && c.image_size_px[1] > 0)
    c.principal_point_px = {0.5 * (c.image_size_px[0] - 1), 0.5 * (c.image_size_px[1] - 1)};
  if (!ctx->present("target.half_size_m")) s->target.half_size_m = 0.0254;
  if (!ctx->present("target.depth_m")) s->target.depth_m = 0.60;
}

// The target has points of its own (target.square, circle or points), not the paper's square.
bool has_own_points(const Context* ctx) {
  return ctx->present("target.square") || ctx->present("target.circle") ||
         ctx->present("target.points");
}

// The work cell renders a real image: its size, its principal point, and the target seen from
// the goal must fit in it.
void check_work_cell_image(Context* ctx, const Spec& s) {
  const CameraSpec& c = s.camera;
  const auto& sz = c.image_size_px;
  constexpr int kMaxSide = 8192;
  if (sz[0] == 0 && sz[1] == 0) {
    ctx->error_at("camera.image_size_px",
                  "the puma560 work cell renders a real image: an infinite image plane ([0, 0]) "
                  "is not possible", "[width, height] > 0, e.g. [640, 480]");
  } else if (sz[0] > kMaxSide || sz[1] > kMaxSide) {
    ctx->error_at("camera.image_size_px", "the rendered image would be " +
                  std::to_string(sz[0]) + "x" + std::to_string(sz[1]) + " pixels",
                  "each side at most " + std::to_string(kMaxSide));
  } else if (sz[0] > 0 && sz[1] > 0) {
    const auto& pp = c.principal_point_px;
    // (A target of its own points: its dots are checked with it, check_work_cell_target.)
    const bool square = !has_own_points(ctx);
    const double f = c.focal_px(), d = s.target.depth_m;
    const double reach =
        f * (s.target.half_size_m + s.servo().plant.puma560()->camera.dot_radius_m) / d + 1.0;
    if (pp[0] < 0 || pp[0] > sz[0] - 1 || pp[1] < 0 || pp[1] > sz[1] - 1)
      ctx->error_at("camera.principal_point_px", "the principal point (" +
                    format_number(pp[0]) + ", " + format_number(pp[1]) + ") is outside the image",
                    "u in 0.." + std::to_string(sz[0] - 1) + ", v in 0.." +
                    std::to_string(sz[1] - 1) + " (OpenCV pixel centres)");
    // At the goal the dots sit at the principal point +- f h / d; the outermost rims must be
    // inside the image (by the 1 px the rendered camera keeps clear), or every episode would
    // end in feature_lost before it starts.
    else if (square && (pp[0] - reach < 0 || pp[0] + reach > sz[0] - 1 || pp[1] - reach < 0 ||
                        pp[1] + reach > sz[1] - 1))
      ctx->error_at("camera.image_size_px", "at the goal the dots reach " +
                    format_number(std::round(reach)) + " px from the principal point: they do "
                    "not fit in the image", "a larger image, a shorter focal length, or a "
                    "smaller target");
  }
}

// The dots, the physics step against the frame, and the goal pose within the joint limits.
void check_work_cell_settings(Context* ctx, const Spec& s) {
  const Puma560PlantSpec& arm = *s.servo().plant.puma560();
  const Puma560Config& p = arm.arm;
  const double dot_radius_m = arm.camera.dot_radius_m;
  if (dot_radius_m >= s.target.half_size_m && !has_own_points(ctx))
    ctx->error_at(ctx->present("plant.dot_radius_m") ? "plant.dot_radius_m" : "target.half_size_m",
                  "dots of radius " + format_number(dot_radius_m) + " m on corners " +
                  format_number(2 * s.target.half_size_m) + " m apart overlap",
                  "plant.dot_radius_m < target.half_size_m");
  // Refused at the key the spec writes (the physics step when it writes both): a frame period
  // of 1e308 s is that key's fault, not the default physics step's.
  const std::string step_key = ctx->present("plant.frame_period_s") &&
                               !ctx->present("plant.physics_dt_s") ? "plant.frame_period_s"
                                                                   : "plant.physics_dt_s";
  // The steps the plant takes per frame: round(frame / step) (plant/puma560_plant.cpp).
  const double steps = std::round(p.frame_period_s / p.physics_dt_s);
  if (p.physics_dt_s > p.frame_period_s)
    ctx->error_at(step_key, "the physics step " + format_number(p.physics_dt_s) +
                  " s is longer than a frame (" + format_number(p.frame_period_s) + " s)",
                  "physics_dt_s <= frame_period_s");
  else if (steps > kMaxPhysicsStepsPerFrame)
    ctx->error_at(step_key, "a frame of " + format_number(p.frame_period_s) + " s is " +
                  (steps < 1e15 ? format_number(steps) : std::string("more than 10^15")) +
                  " physics steps of " + format_number(p.physics_dt_s) + " s",
                  "at most " + format_number(kMaxPhysicsStepsPerFrame) + " physics steps per "
                  "frame (round(frame_period_s / physics_dt_s))");
  const JointVector lo = puma560::joint_lower_rad(), hi = puma560::joint_upper_rad();
  for (int i = 0; i < 6; ++i) {
    const double q = rad_from_deg(arm.goal_joints_deg[i]);  // as the plant converts it
    if (q <= lo[i] + p.joint_limit_margin_rad || q >= hi[i] - p.joint_limit_margin_rad) {
      ctx->error_at(ctx->present(index("plant.goal_joints_deg", i))
                        ? index("plant.goal_joints_deg", i) : "plant.goal_joints_deg",
                    "joint " + std::to_string(i + 1) + " at " +
                    format_number(arm.goal_joints_deg[i]) + " deg is not inside its limits",
                    format_number(std::round(deg_from_rad(lo[i]))) + " < q" +
                    std::to_string(i + 1) + " < " +
                    format_number(std::round(deg_from_rad(hi[i]))) +
                    " deg, clear of joint_limit_margin_rad");
    }
  }
}

// The rendered camera's noise is per pixel (plant.sensor_noise_grey); there is no separate
// feature-noise model on the arm (the paper's experiments added none, section 3.5).
void check_work_cell_noise(Context* ctx, const Spec& s) {
  if (s.noise.kind != "gaussian")
    ctx->error_at("noise.kind", "noise kind " + s.noise.kind + " is not used on the puma560 "
                  "work cell", "noise.kind: gaussian, and plant.sensor_noise_grey for image noise");
  for (double sigma : s.noise.sigma_px.values)
    if (sigma != 0) {
      ctx->error_at("noise.sigma_px", "pixel noise sigma_px " + format_number(sigma) +
                    " is not used on the puma560 work cell",
                    "noise.sigma_px: 0, and plant.sensor_noise_grey for image noise");
      break;
    }
}

// Controllers: options each law can run (its IsValid), gains for entries that exist.
void validate_controllers(Context* ctx, ServoStudySpec* s) {
  // The spec-wide options hold every law's: each must be valid whichever laws run.
  for (const std::string& law : controller_names()) {
    ControllerOptions o;
    static_cast<LawOptions&>(o) = s->options;
    if (const std::optional<OptionProblem> p = controller_options_problem(law, o)) {
      const std::string path = join("options", p->key);
      if (ctx->present(path)) ctx->error_at(path, p->message, p->expected);
    }
  }
  for (size_t i = 0; i < s->controllers.size(); ++i) {
    const ControllerEntry& e = s->controllers[i];
    if (e.kind != ControllerEntry::Kind::kLaw || !is_registered_law(e.law)) continue;
    ControllerOptions o;
    static_cast<LawOptions&>(o) = e.options;
    const std::optional<OptionProblem> p = controller_options_problem(e.law, o);
    if (!p) continue;
    const std::string own = join(join(index("controllers", i), "options"), p->key);
    if (ctx->present(own)) ctx->error_at(own, p->message, p->expected);
    // Otherwise the spec-wide key is wrong and reported above.
  }
  const std::vector<std::string> names = s->controller_names();
  const std::set<std::string> named(names.begin(), names.end());
  std::vector<std::string> keys = {"auto"};
  for (const std::string& c : names) keys.push_back(c);
  for (const std::string& c : controller_names())
    if (!named.count(c)) keys.push_back(c);
  // An entry refused in controllers is no name for gains to be wrong about.
  const bool entries_known = !erred(ctx, "controllers");
  for (const auto& [k, mark] : ctx->gains_entry_keys)
    if (!named.count(k)) {
      s->gains.explicit_gains.erase(k);
      if (entries_known) ctx->error(join("gains", k), mark, unknown_value("key", k, keys), one_of(keys));
    }
}

// plant: the work cell's defaults for the camera and target (section 3.5) where the spec
// leaves them out; combinations the cell cannot run. (Its keys are the reader's.)
void validate_plant(Context* ctx, Spec* s) {
  if (!s->servo().plant.is_puma560()) return;
  apply_work_cell_defaults(ctx, s);
  check_work_cell_image(ctx, *s);
  check_work_cell_settings(ctx, *s);
  check_work_cell_noise(ctx, *s);
}

// The whole grid is expanded in memory (~250 bytes an episode): a grid that cannot be is a
// spec error, not an out-of-memory crash of vsrun.
void check_episode_count(Context* ctx, const Spec& s) {
  // The homography study's grid: its poses, noise levels and trials.
  const size_t controllers = s.is_servo() ? s.servo().controllers.size() : 1;
  const size_t depths = s.is_servo() ? s.servo().depth.size() : 1;
  const double n = static_cast<double>(std::max<size_t>(1, controllers)) *
                   std::max<size_t>(1, s.task.magnitudes.values.size()) *
                   std::max<size_t>(1, depths) *
                   std::max<size_t>(1, s.noise.sigma_px.values.size()) * s.noise.trials;
  char count[32];
  std::snprintf(count, sizeof count, n < 1e15 ? "%.0f" : "%.3g", n);
  if (n > kMaxEpisodes)
    ctx->error_at("", std::string("the grid has ") + count + " episodes",
                  "at most " + std::to_string(kMaxEpisodes) + " (split the study into specs)");
}

// task.distribution.<part>: uniform's bounds in order, and normal's |mean| and sigma, at most
// `max_value` (1000 m, 180 deg) so that every draw is a finite pose; each kind's keys only
// with that kind.
void check_magnitude_distribution(Context* ctx, const MagnitudeDistributionSpec& d,
                                  const std::string& path, double max_value) {
  const std::pair<const char*, const char*> keys[] = {
      {"min", "uniform"}, {"max", "uniform"}, {"mean", "normal"}, {"sigma", "normal"}};
  for (const auto& [key, kind] : keys)
    if (ctx->present(join(path, key)) && d.kind != kind && !erred(ctx, join(path, "kind")))
      ctx->error_at(join(path, key), join(path, key) + " is only used with kind: " + kind,
                    join(path, "kind") + ": " + kind + ", or no " + join(path, key));
  if (d.kind == "normal") {
    if (std::abs(d.mean) > max_value)
      ctx->error_at(join(path, "mean"), "mean " + format_number(d.mean) + " is out of range",
                    "in " + format_number(-max_value) + ".." + format_number(max_value));
    if (d.sigma > max_value)
      ctx->error_at(join(path, "sigma"), "sigma " + format_number(d.sigma) + " is out of range",
                    "at most " + format_number(max_value));
  }
  if (d.kind != "uniform") return;
  if (d.max < d.min)
    ctx->error_at(join(path, "max"), "max " + format_number(d.max) + " is below min " +
                  format_number(d.min), "max >= min");
  else if (d.max > max_value)
    ctx->error_at(join(path, "max"), "max " + format_number(d.max) + " is out of range",
                  "at most " + format_number(max_value));
}

// The target's points (goal frame) of a spec, for the checks that need them (the runtime's
// own is sweep.h target_of).
TargetPoints target_points_in(const Spec& s) { return target_of(s.target).all_points_goal(); }

MagnitudeDistribution magnitude_distribution_of(const MagnitudeDistributionSpec& d,
                                                double (*to_si)(double)) {
  MagnitudeDistribution m;
  m.kind = d.kind == "normal" ? MagnitudeDistribution::Kind::kNormal
                              : MagnitudeDistribution::Kind::kUniform;
  m.min = to_si(d.min);
  m.max = to_si(d.max);
  m.mean = to_si(d.mean);
  m.sigma = to_si(d.sigma);
  return m;
}

PoseDistribution pose_distribution_of(const TaskSpec& t) {
  return {magnitude_distribution_of(t.distribution.translation_m, [](double m) { return m; }),
          magnitude_distribution_of(t.distribution.rotation_deg, &rad_from_deg)};
}


// The farthest a start may put the camera from the goal, m: listed, scaled or drawn.
constexpr double kMaxStartDistanceM = 1e3;
// The largest rotation a start may give the camera, deg: a full turn (a larger one is a
// rotation by less, written so that its angle loses digits).
constexpr double kMaxStartRotationDeg = 360;

// task kinds poses and random_pose: their keys only with them, the implied magnitudes (the
// pose indices), and random poses that can be drawn.
void validate_indexed_poses(Context* ctx, Spec* s) {
  TaskSpec& t = s->task;
  const std::string kind = task_name(t.kind);
  const bool kind_known = !erred(ctx, "task.kind");  // else the kind's keys are not judged
  if (ctx->present("task.poses") && t.kind != TaskKind::kPoses && kind_known)
    ctx->error_at("task.poses", "task.poses is only used with kind: poses",
                  "no task.poses for kind " + kind);
  for (const char* key : {"count", "distribution"})
    if (ctx->present(std::string("task.") + key) && t.kind != TaskKind::kRandomPose && kind_known)
      ctx->error_at(std::string("task.") + key, std::string("task.") + key +
                    " is only used with kind: random_pose", "no task." + std::string(key) +
                    " for kind " + kind);
  if (!indexes_poses(t.kind)) return;
  if (ctx->present("task.magnitudes"))
    return ctx->error_at("task.magnitudes", "task.magnitudes is implied by kind " + kind +
                         " (the pose index 0..N-1)", "no task.magnitudes");
  const int n = t.kind == TaskKind::kPoses ? static_cast<int>(t.poses.size()) : t.count;
  t.magnitudes.values.clear();
  for (int i = 0; i < n; ++i) t.magnitudes.values.push_back(i);
  if (t.kind != TaskKind::kRandomPose || n < 1) return;
  check_magnitude_distribution(ctx, t.distribution.translation_m,
                               "task.distribution.translation_m", kMaxStartDistanceM);
  check_magnitude_distribution(ctx, t.distribution.rotation_deg,
                               "task.distribution.rotation_deg", 180);
}

// random_pose: poses the distribution can give (run when the rest of the spec is valid: the
// draws need its lens and target).
void check_random_poses(Context* ctx, const Spec& s) {
  if (s.task.kind != TaskKind::kRandomPose) return;
  const RandomPoses drawn = draw_spec_poses(s);
  if (!drawn.complete)
    ctx->error_at("task.distribution", "pose " + std::to_string(drawn.poses.size()) +
                  " was redrawn 1000 times: the distribution almost never puts the whole target "
                  "in front of the camera and on the image", "a distribution of starts the "
                  "camera sees (smaller translations or rotations)");
}

// kinds pose and poses: every listed start is one the camera sees (every point of the target in
// front of it and on the image), the condition random poses are redrawn on; from any other
// start every episode ends at iteration 0 (depth, or feature_lost) and measures nothing. The
// homography study holds every kind's poses to it: it estimates from the points as imaged, and a
// point behind the camera or off a finite image has no image to estimate from.
void check_listed_starts(Context* ctx, const Spec& s) {
  const TaskSpec& t = s.task;
  const bool study_poses = s.is_homography() && t.kind != TaskKind::kRandomPose;
  if (t.kind != TaskKind::kPose && t.kind != TaskKind::kPoses && !study_poses) return;
  const Lens lens = lens_of(s.camera);
  const Target target = target_of(s.target);
  const TargetPoints P = target.all_points_goal();
  Task task;
  task.kind = t.kind;
  task.feature_axis = t.feature_axis;
  for (int k = 0; k < 3; ++k) {  // as sweep's task_of converts them
    task.pose_translation_m(k) = t.pose_translation_m[k];
    task.pose_theta_u_rad(k) = rad_from_deg(t.pose_theta_u_deg[k]);
  }
  for (const RigidSpec& r : t.poses)
    task.poses.push_back(Puma560Config::pose_of(r.translation_m, r.theta_u_deg));
  for (size_t i = 0; i < t.magnitudes.values.size(); ++i) {
    const double m = t.magnitudes.values[i];
    const Pose T = initial_camera_pose(task, m, target);
    // Farther than random poses may be drawn (task.distribution), a start loses the target to
    // round-off: every projection ~1e-300 of the image.
    const bool near = T.t.stableNorm() <= kMaxStartDistanceM;  // no overflow at 1e308
    if (near && target_in_view(lens, P, T)) continue;
    const bool listed = t.kind == TaskKind::kPoses;
    const std::string where = listed ? elem_path(ctx, "task.poses", i)
                              : ctx->present("task.magnitudes") ? elem_path(ctx, "task.magnitudes", i)
                              : t.kind == TaskKind::kPose ? std::string("task.pose")
                                                          : std::string("task");
    const std::string start = listed ? "pose " + std::to_string(i) : "magnitude " + format_number(m);
    if (!near)
      ctx->error_at(where, start + " starts the camera " + format_number(T.t.stableNorm()) +
                    " m from the goal", "at most " + format_number(kMaxStartDistanceM) + " m");
    else
      ctx->error_at(where, start + " starts the camera where a point of the target is behind it "
                    "or off the image",
                    "a start the camera sees (the whole target in front of it and on the image)");
    return;
  }
}

// The rotation of a start written as a scaled or listed theta u is at most a full turn
// (kMaxStartRotationDeg): a scale of 1e308 would make its angle infinite, and a rotation vector
// beyond a turn is one of less written so that its angle has lost digits. (The rotation kinds'
// magnitudes are angles themselves, any finite number of degrees.)
void check_rotation_magnitudes(Context* ctx, const Spec& s) {
  const TaskSpec& t = s.task;
  const std::string bound = format_number(kMaxStartRotationDeg);
  if (t.kind == TaskKind::kPose) {
    const double per_unit_deg = Eigen::Map<const Eigen::Vector3d>(t.pose_theta_u_deg.data()).stableNorm();
    for (size_t i = 0; i < t.magnitudes.values.size(); ++i) {
      const double m = t.magnitudes.values[i];
      if (!(std::abs(m) * per_unit_deg <= kMaxStartRotationDeg)) {
        const std::string where = ctx->present("task.magnitudes")
                                      ? elem_path(ctx, "task.magnitudes", i) : std::string("task.pose");
        ctx->error_at(where, "magnitude " + format_number(m) + " rotates the camera by " +
                      format_number(std::abs(m) * per_unit_deg) + " deg, more than a full turn",
                      "|magnitude| x |pose.theta_u_deg| at most " + bound + " deg");
        return;
      }
    }
  }
  if (t.kind == TaskKind::kPoses)
    for (size_t i = 0; i < t.poses.size(); ++i) {
      const double angle = Eigen::Map<const Eigen::Vector3d>(t.poses[i].theta_u_deg.data()).stableNorm();
      if (!(angle <= kMaxStartRotationDeg)) {
        ctx->error_at(join(index("task.poses", i), "theta_u_deg"), "pose " + std::to_string(i) +
                      " rotates the camera by " + format_number(angle) +
                      " deg, more than a full turn", "|theta_u_deg| at most " + bound + " deg");
        return;
      }
    }
}

// task: the pose task's one implied magnitude, the keys of one kind only, and starts in front
// of the target.
void validate_task(Context* ctx, Spec* s) {
  const TaskSpec& t = s->task;
  if (t.kind == TaskKind::kPose && s->task.magnitudes.values.empty())
    s->task.magnitudes.values = {1.0};
  validate_indexed_poses(ctx, s);
  const bool kind_known = !erred(ctx, "task.kind");  // else the kind's keys are not judged
  if (ctx->present("task.pose") && t.kind != TaskKind::kPose && kind_known)
    ctx->error_at("task.pose", "task.pose is only used with kind: pose",
                  "no task.pose for kind " + std::string(task_name(t.kind)));
  if (ctx->present("task.feature_axis") && t.kind != TaskKind::kFeatureRotation && kind_known)
    ctx->error_at("task.feature_axis", "task.feature_axis is only used with kind: feature_rotation",
                  "no task.feature_axis for kind " + std::string(task_name(t.kind)));
  if (t.kind == TaskKind::kOpticalAxisTranslation) {
    // The camera starts at depth_m - magnitude from the target plane (positive = toward it);
    // a target of its own points: from its nearest point.
    const bool paper = s->target.shape == TargetShape::kPaperSquare;
    const double nearest =
        paper ? s->target.depth_m : target_of(s->target).all_points_goal().row(2).minCoeff();
    for (size_t i = 0; i < t.magnitudes.values.size(); ++i) {
      const double m = t.magnitudes.values[i];
      if (m >= nearest) {
        ctx->error_at(elem_path(ctx, "task.magnitudes", i), "magnitude " + format_number(m) +
                             (paper ? " m puts the camera on or behind the target plane"
                                    : " m puts the camera on or behind a point of the target"),
                      (paper ? "magnitudes < target.depth_m = "
                             : "magnitudes < the nearest point's depth ") + format_number(nearest));
        break;
      }
      if (m < -kMaxStartDistanceM) {
        ctx->error_at(elem_path(ctx, "task.magnitudes", i), "magnitude " + format_number(m) +
                      " m starts the camera more than " + format_number(kMaxStartDistanceM) +
                      " m from the goal", "magnitudes >= " + format_number(-kMaxStartDistanceM));
        break;
      }
    }
  }
  check_rotation_magnitudes(ctx, *s);
}

void check_image_size(Context* ctx, const Spec& s) {
  const auto& sz = s.camera.image_size_px;
  if ((sz[0] == 0) != (sz[1] == 0))
    ctx->error_at("camera.image_size_px", "one side of the image is 0",
                  "[0, 0] (infinite image) or both sides > 0");
}

// The ideal camera's finite image must hold the target seen from the goal, or every episode
// would end in feature_lost before it starts. (The work cell checks its dots' rims itself.)
void check_goal_on_image(Context* ctx, const Spec& s) {
  const auto& sz = s.camera.image_size_px;
  if ((s.is_servo() && s.servo().plant.is_puma560()) || sz[0] <= 0 || sz[1] <= 0) return;
  const Lens lens = lens_of(s.camera);
  if (!target_in_view(lens, target_points_in(s), Pose{}))
    ctx->error_at("camera.image_size_px", "at the goal the target's points are not all on the " +
                  std::to_string(sz[0]) + "x" + std::to_string(sz[1]) + " image (principal "
                  "point (" + format_number(s.camera.principal_point_px[0]) + ", " +
                  format_number(s.camera.principal_point_px[1]) + "))",
                  "a larger image, a principal point near its centre, a shorter focal length, "
                  "or a smaller target");
}

// camera.distortion: a lens model is fitted over an image, so it needs a finite one, and it
// must not fold over inside it (the radial map r -> r (1 + k1 r^2 + k2 r^4 + k3 r^6) increasing
// out to the image's farthest corner), or two points would have one image.
void check_distortion(Context* ctx, const Spec& s) {
  const DistortionSpec& ds = s.camera.distortion;
  const Distortion d{ds.k1, ds.k2, ds.p1, ds.p2, ds.k3};
  if (!d.any()) {
    // Features as the image has them (undistort: false) differ from the pinhole's only by a
    // distortion: without one the key says nothing, and most likely the distortion was lost.
    if (!s.camera.undistort && ctx->present("camera.undistort") && !erred(ctx, "camera.distortion"))
      ctx->error_at("camera.undistort", "camera.undistort: false leaves the image pixels "
                    "distorted, and camera.distortion gives no distortion",
                    "a non-zero camera.distortion, or no camera.undistort");
    return;
  }
  if (!s.is_servo())
    return ctx->error_at("camera.distortion", "the homography study measures the pinhole "
                         "projection: camera.distortion is only used with study: servo",
                         "study: servo, or no camera.distortion");
  const auto& sz = s.camera.image_size_px;
  if (erred(ctx, "camera.image_size_px")) return;  // no image to fit the lens over
  if (sz[0] <= 0 || sz[1] <= 0)
    return ctx->error_at("camera.distortion", "a distorted lens needs a finite image",
                         "camera.image_size_px: [width, height] > 0");
  const auto& pp = s.camera.principal_point_px;
  const double du = std::max(std::abs(-0.5 - pp[0]), std::abs(sz[0] - 0.5 - pp[0]));
  const double dv = std::max(std::abs(-0.5 - pp[1]), std::abs(sz[1] - 0.5 - pp[1]));
  const double corner = std::hypot(du, dv) / s.camera.focal_px();  // normalized radius
  const double fold = fold_radius(d);
  if (std::isfinite(fold) && distorted_radius(d, fold) <= corner)
    return ctx->error_at("camera.distortion", "the radial distortion folds over at normalized "
                         "radius " + format_number(std::round(fold * 1e4) / 1e4) + ", inside the "
                         "image (its corner is at " + format_number(std::round(corner * 1e4) / 1e4) +
                         ")", "coefficients whose radial map increases out to the image's corners");
  // The features handed on are the measured pixels undistorted: the undistortion must invert
  // the distortion wherever the camera images a point, the goal's points among them.
  if (!s.camera.undistort) return;
  const UndistortionRoundTrip trip = undistortion_round_trip(lens_of(s.camera), target_points_in(s));
  if (!(trip.worst_px <= kMaxUndistortionErrorPx))
    ctx->error_at("camera.distortion", "undistorting the image does not give back the pinhole "
                  "projection: at image pixel (" +
                  format_number(std::round(trip.worst_image_px.x() * 10) / 10) + ", " +
                  format_number(std::round(trip.worst_image_px.y() * 10) / 10) + ") it " +
                  (std::isfinite(trip.worst_px)
                       ? "is " + format_number(std::round(trip.worst_px * 1e3) / 1e3) + " px off"
                       : std::string("gives no finite pixel")) +
                  " (cv::undistortPoints does not converge there)",
                  "coefficients whose undistortion is within " +
                  format_number(kMaxUndistortionErrorPx) + " px over the image, or "
                  "camera.undistort: false");
}

// noise: a kind's own keys only with that kind.
void check_noise_keys(Context* ctx, const Spec& s) {
  if (!s.is_servo() && s.noise.kind != "gaussian")
    ctx->error_at("noise.kind", "the homography study adds Gaussian noise: noise kind " +
                  s.noise.kind + " is only used with study: servo",
                  "noise.kind: gaussian, or study: servo");
  const std::pair<const char*, const char*> keys[] = {
      {"quantization_px", "uniform_quantization"},
      {"outlier_probability", "gaussian_with_outliers"},
      {"outlier_px", "gaussian_with_outliers"}};
  for (const auto& [key, kind] : keys)
    if (ctx->present(std::string("noise.") + key) && s.noise.kind != kind && !erred(ctx, "noise.kind"))
      ctx->error_at(std::string("noise.") + key, std::string("noise.") + key +
                    " is only used with kind: " + kind, "noise.kind: " + std::string(kind) +
                    ", or no noise." + key);
}

void check_gains_given(Context* ctx, const ServoStudySpec& s) {
  if (s.gains.automatic) return;
  for (const std::string& c : s.controller_names())
    if (!s.gains.explicit_gains.count(c) && !erred(ctx, join("gains", c)))
      ctx->error_at("gains", "no gains for controller '" + c + "' and auto is false",
                    "gains." + c + ": [6 gains], or auto");
}

// The first of `paths` the spec writes; the last when it writes none.
std::string first_present(const Context* ctx, const std::vector<std::string>& paths) {
  for (const std::string& p : paths)
    if (ctx->present(p)) return p;
  return paths.back();
}

// spec_yaml.h's dofs_the_task_displaces.
std::array<bool, 6> task_dofs(const Spec& s) {
  std::array<bool, 6> needed{};  // (Tx, Ty, Tz, wx, wy, wz)
  bool any_motion = indexes_poses(s.task.kind);  // magnitudes are pose indices there
  for (double m : s.task.magnitudes.values) any_motion = any_motion || m != 0;
  if (!any_motion) return needed;
  switch (s.task.kind) {
    case TaskKind::kOpticalAxisRotation: needed[5] = true; break;
    case TaskKind::kOpticalAxisTranslation: needed[2] = true; break;
    case TaskKind::kCameraYRotation: needed[4] = true; break;
    case TaskKind::kFeatureRotation:
      needed[s.task.feature_axis == 'x' ? 3 : 4] = true;
      break;
    case TaskKind::kPose:
      for (int i = 0; i < 3; ++i) {
        needed[i] = s.task.pose_translation_m[i] != 0;
        needed[3 + i] = s.task.pose_theta_u_deg[i] != 0;
      }
      break;
    case TaskKind::kPoses:
      for (const RigidSpec& r : s.task.poses)
        for (int i = 0; i < 3; ++i) {
          needed[i] = needed[i] || r.translation_m[i] != 0;
          needed[3 + i] = needed[3 + i] || r.theta_u_deg[i] != 0;
        }
      break;
    case TaskKind::kRandomPose: {
      // A random direction and axis: every translation and every rotation DOF.
      auto moves = [](const MagnitudeDistributionSpec& d) {
        return d.kind == "uniform" ? d.max > 0 : d.mean != 0 || d.sigma > 0;
      };
      const bool t = moves(s.task.distribution.translation_m);
      const bool w = moves(s.task.distribution.rotation_deg);
      for (int i = 0; i < 3; ++i) {
        needed[i] = t;
        needed[3 + i] = w;
      }
      break;
    }
  }
  return needed;
}

// A camera that never moves is "steady" at once and counts as a success: gains of zero for a
// degree of freedom the task displaces, and intrinsics that put every feature within a pixel
// of the principal point, would make every episode a "success" of a camera that did nothing.
void check_task_can_move(Context* ctx, const Spec& s) {
  bool any_motion = indexes_poses(s.task.kind);  // magnitudes are pose indices there
  for (double m : s.task.magnitudes.values) any_motion = any_motion || m != 0;
  if (!any_motion) return;
  // A feature axis refused already is not known: its rotation DOF is not checked then.
  const std::array<bool, 6> needed = erred(ctx, "task.feature_axis") &&
                                             s.task.kind == TaskKind::kFeatureRotation
                                         ? std::array<bool, 6>{}
                                         : task_dofs(s);
  static const char* kDof[6] = {"Tx", "Ty", "Tz", "wx", "wy", "wz"};
  static const GainsSpec kNoGains;  // the homography study has none
  for (const auto& [name, g] : (s.is_servo() ? s.servo().gains : kNoGains).explicit_gains)
    for (int k = 0; k < 6; ++k)
      if (needed[k] && g[k] == 0) {
        const std::string path = index(join("gains", name), k);
        ctx->error_at(ctx->present(path) ? path : join("gains", name),
                      "the gain of " + std::string(kDof[k]) + " is 0, and the task needs " + kDof[k] +
                          ": the camera would never move, and 'steady' would count as success",
                      "a gain > 0 for every degree of freedom the task displaces");
        break;
      }
  // The goal image's features are half_size_m * focal_px / depth_m from the principal point;
  // a target of its own points: the farthest point's offset on u or v.
  double offset_px = s.target.half_size_m * s.camera.focal_px() / s.target.depth_m;
  if (s.target.shape != TargetShape::kPaperSquare) {
    const TargetPoints P = target_of(s.target).all_points_goal();
    offset_px = 0;
    for (int i = 0; i < P.cols(); ++i)
      if (P(2, i) > 0)
        offset_px = std::max(offset_px, P.col(i).head<2>().cwiseAbs().maxCoeff() / P(2, i) *
                                            s.camera.focal_px());
  }
  // A target refused already (its goal image degenerate, say) is not also one at 0 px.
  if (!(offset_px >= 1.0) && !erred(ctx, "target"))
    ctx->error_at(first_present(ctx, {"camera.focal_length_m", "camera.pixel_size_m",
                                      "target.half_size_m", "target.depth_m", "camera"}),
                  "the target's corners are " + format_number(offset_px) +
                      " px from the principal point at the goal: every feature is (nearly) 0 px",
                  "a camera and target with features at least 1 px apart (focal_length_m / "
                  "pixel_size_m * target.half_size_m / target.depth_m >= 1)");
}

// The excursion rule halts an episode once a feature is farther than halt.excursion_px from the
// principal point: a goal whose features lie there already would halt every episode as it
// nears the goal.
void check_goal_within_excursion(Context* ctx, const Spec& s) {
  const Lens lens = lens_of(s.camera);
  const TargetPoints P = target_points_in(s);
  if (!(P.row(2).array() > 0).all()) return;  // refused at the target
  // The goal features as the controllers get them (Lens::features): the image pixels, or with
  // undistort the pinhole projection.
  Eigen::Matrix2Xd px(2, P.cols());
  if (lens.distorted() && !lens.undistorts()) {
    lens.image_px(P, px);
  } else {
    for (Eigen::Index i = 0; i < P.cols(); ++i) px.col(i) = lens.intrinsics().project(P.col(i));
  }
  const Eigen::Vector2d pp(s.camera.principal_point_px[0], s.camera.principal_point_px[1]);
  const double radius_px = (px.colwise() - pp).colwise().norm().maxCoeff();
  const HaltRules& halt = s.servo().halt;
  if (radius_px < halt.excursion_px) return;
  std::string target_key = "target";
  for (const char* k : {"target.points", "target.circle", "target.square", "target.half_size_m"})
    if (ctx->present(k)) {
      target_key = k;
      break;
    }
  ctx->error_at(first_present(ctx, {"halt.excursion_px", target_key, "camera.focal_length_m",
                                    "camera.pixel_size_m", "halt"}),
                "at the goal the target's features are up to " +
                format_number(std::round(radius_px * 10) / 10) + " px from the principal point, "
                "beyond halt.excursion_px (" + format_number(halt.excursion_px) + "): every "
                "episode nearing the goal would halt as an excursion",
                "halt.excursion_px above " + format_number(std::ceil(radius_px)) + ", or a " +
                target_key + " and camera whose goal image is nearer the principal point");
}

// What a selection (an expectation's where, a record entry) names must be what the spec runs:
// a selection that matches no episode is an error of the spec, found before anything runs.
// `path` is the selection's key, e.g. "expect[0].where" or "record[1]".

// What the selections are checked against, and which of those keys have errors of their own
// already (a selection is not checked against a refused key: that would only repeat its error).
struct SelectionAxes {
  explicit SelectionAxes(const Context* ctx)
      : controllers(!erred(ctx, "controllers")), depth(!erred(ctx, "depth")),
        task_kind(!erred(ctx, "task.kind")),
        magnitudes(task_kind && !erred(ctx, "task.magnitudes") && !erred(ctx, "task.count") &&
                   !erred(ctx, "task.poses")),
        sigma_px(!erred(ctx, "noise.sigma_px")), trials(!erred(ctx, "noise.trials")) {}
  bool controllers, depth, task_kind, magnitudes, sigma_px, trials;
};

void check_controllers_run(Context* ctx, const Spec& s, const SelectionAxes& ok,
                           const std::string& path, const std::vector<std::string>& names) {
  const std::vector<std::string> entries = s.servo().controller_names();
  // No controllers, or some refused (the key missing, empty, or an entry wrong): that error is
  // reported once, where it is; checking selections against them would only repeat it.
  if (entries.empty() || !ok.controllers) return;
  const std::set<std::string> known(entries.begin(), entries.end());
  for (size_t k = 0; k < names.size(); ++k) {
    if (known.count(names[k])) continue;
    std::string m = "controller '" + names[k] + "' is not in controllers";
    const std::string near = did_you_mean(names[k], entries);
    if (!near.empty()) m += ", did you mean '" + near + "'?";
    ctx->error_at(elem_path(ctx, join(path, "controller"), k), m, one_of(entries));
  }
}

void check_depths_run(Context* ctx, const Spec& s, const SelectionAxes& ok,
                      const std::string& path, const std::vector<DepthMode>& modes) {
  if (!ok.depth) return;  // reported there
  for (size_t k = 0; k < modes.size(); ++k)
    if (std::find(s.servo().depth.begin(), s.servo().depth.end(), modes[k]) == s.servo().depth.end()) {
      std::vector<std::string> d;
      for (DepthMode m : s.servo().depth) d.push_back(depth_word(m));
      ctx->error_at(elem_path(ctx, join(path, "depth"), k),
                    "depth '" + depth_word(modes[k]) + "' is not in depth", one_of(d));
    }
}

// Each of `values` (the selection's `key`) must be a value of the grid axis `axis`.
void check_on_axis(Context* ctx, const std::string& path, const std::string& key,
                   const std::vector<double>& values, const std::string& axis,
                   const std::vector<double>& grid) {
  const std::vector<double> sorted_grid = sorted(grid);
  for (size_t k = 0; k < values.size(); ++k)
    if (!on_grid(sorted_grid, values[k]))
      ctx->error_at(elem_path(ctx, join(path, key), k),
                    key + " " + format_number(values[k]) + " is not on " + axis,
                    "one of: " + grid_text(grid));
}

// A filter's values must be on the axis; a range must hold at least one of its values.
void check_filter_on_axis(Context* ctx, const std::string& path, const std::string& key,
                          const ValueFilter& f, const std::string& axis,
                          const std::vector<double>& grid) {
  if (!f.is_range) return check_on_axis(ctx, path, key, f.values, axis, grid);
  if (std::none_of(grid.begin(), grid.end(), [&](double g) { return f.matches(g); }))
    ctx->error_at(join(path, key), "no value of " + axis + " lies in " + format_number(f.from) +
                      ".." + format_number(f.to), "a range holding one of: " + grid_text(grid));
}

void check_expectation_selections(Context* ctx, const Spec& s) {
  const SelectionAxes ok(ctx);
  for (size_t i = 0; i < s.servo().expect.size(); ++i) {
    const ExpectationWhere& w = s.servo().expect[i].where;
    const std::string p = join(index("expect", i), "where");
    check_controllers_run(ctx, s, ok, p, w.controller);
    check_depths_run(ctx, s, ok, p, w.depth);
    for (size_t k = 0; k < w.task.size() && ok.task_kind; ++k)
      if (w.task[k] != task_name(s.task.kind))
        ctx->error_at(elem_path(ctx, join(p, "task"), k),
                      "task '" + w.task[k] + "' is not the spec's task",
                      std::string(task_name(s.task.kind)));
    if (ok.magnitudes)
      check_filter_on_axis(ctx, p, "magnitude", w.magnitude, "task.magnitudes",
                           s.task.magnitudes.values);
    if (ok.sigma_px)
      check_filter_on_axis(ctx, p, "sigma_px", w.sigma_px, "noise.sigma_px",
                           s.noise.sigma_px.values);
  }
}

void check_record_selections(Context* ctx, const Spec& s) {
  const SelectionAxes ok(ctx);
  for (size_t i = 0; i < s.servo().record.size(); ++i) {
    const EpisodeSelector& r = s.servo().record[i];
    const std::string p = index("record", i);
    check_controllers_run(ctx, s, ok, p, r.controller);
    if (ok.magnitudes)
      check_on_axis(ctx, p, "magnitude", r.magnitude, "task.magnitudes", s.task.magnitudes.values);
    check_depths_run(ctx, s, ok, p, r.depth);
    if (ok.sigma_px)
      check_on_axis(ctx, p, "sigma_px", r.sigma_px, "noise.sigma_px", s.noise.sigma_px.values);
    for (size_t k = 0; k < r.trial.size() && ok.trials; ++k)
      if (r.trial[k] >= s.noise.trials)
        ctx->error_at(elem_path(ctx, join(p, "trial"), k),
                      "trial " + std::to_string(r.trial[k]) + " is not run (noise.trials is " +
                          std::to_string(s.noise.trials) + ")",
                      "a trial in 0.." + std::to_string(s.noise.trials - 1));
  }
}

// Trajectories are kept in memory until the results are written: what the record entries may
// select is bounded. Counted per entry (an episode two entries select counts twice), each
// episode as max_iterations + 1 rows.
void check_recorded_rows(Context* ctx, const Spec& s) {
  auto matching = [](const auto& wanted, const auto& grid) -> double {
    if (wanted.empty()) return static_cast<double>(std::max<size_t>(1, grid.size()));
    const auto sorted_grid = sorted(grid);
    double n = 0;
    for (const auto& w : wanted)
      n += std::binary_search(sorted_grid.begin(), sorted_grid.end(), w);
    return n;
  };
  double rows = 0;
  const ServoStudySpec& servo = s.servo();
  for (const EpisodeSelector& r : servo.record) {
    double trials = 0;
    for (int t : r.trial) trials += t < s.noise.trials;
    if (r.trial.empty()) trials = s.noise.trials;
    rows += matching(r.controller, servo.controller_names()) * matching(r.magnitude, s.task.magnitudes.values) *
            matching(r.depth, servo.depth) * matching(r.sigma_px, s.noise.sigma_px.values) * trials *
            (static_cast<double>(servo.halt.max_iterations) + 1);
  }
  if (rows > kMaxRecordedRows)
    ctx->error_at("record", "the recorded episodes may keep " + format_number(rows) +
                                " trajectory rows (episodes x (halt.max_iterations + 1))",
                  "at most " + format_number(kMaxRecordedRows) +
                      " (record fewer episodes, or lower halt.max_iterations)");
}

// The laws that estimate a homography of the target's plane (HVS, KD, 2.5D).
bool needs_planar_target(const std::string& law) {
  return law == "hvs" || law == "kd" || law == "2.5d";
}

// The goal image must span the image plane. Points whose goal image lies within a pixel of one
// line (a target plane through the goal camera centre, d* ~ 0, images as a line) leave the
// homography and the interaction matrix without a goal to servo to; the pixel is the 1 px the
// goal features must be from the principal point (check_task_can_move). False when refused.
bool check_goal_image_spread(Context* ctx, const Spec& s, const std::string& at,
                             const Target& target) {
  const double f = s.camera.focal_px();
  if (!(f > 0) || !std::isfinite(f)) return true;  // the camera's own error
  const TargetPoints P = target.all_points_goal();
  const Eigen::Index n = P.cols();
  Eigen::Matrix2Xd px(2, n);
  for (Eigen::Index i = 0; i < n; ++i) px.col(i) = f * P.col(i).head<2>() / P(2, i);
  const Eigen::Vector2d c = px.rowwise().mean();
  const Eigen::Matrix2d S = (px.colwise() - c) * (px.colwise() - c).transpose();
  const Eigen::Vector2d across = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvectors().col(0);
  const double off_px = ((px.colwise() - c).transpose() * across).cwiseAbs().maxCoeff();
  if (off_px >= kMinGoalImageSpreadPx) return true;
  ctx->error_at(at, "at the goal the target's points image within " +
                format_number(std::round(off_px * 1e3) / 1e3) + " px of one line" +
                (target.planar() ? " (their plane passes " +
                                       format_number(std::round(target.distance_goal_m() * 1e6) / 1e6) +
                                       " m from the goal camera centre)"
                                 : std::string()) +
                ": the goal image is degenerate",
                "points whose goal image is at least " + format_number(kMinGoalImageSpreadPx) +
                " px off their least-squares line (a target plane farther from the goal camera)");
  return false;
}

// The work cell draws a target of its own points as dots on the target's plane and must find
// each at the goal: the points on one plane, their dots apart, each dot whole on the image and
// found where its point projects (camera/rendered_camera.h GoalDots).
void check_work_cell_target(Context* ctx, const Spec& s, const std::string& at,
                            const Target& target) {
  if (!target.planar())
    return ctx->error_at(at, "the puma560 work cell renders each point as a dot on the target's "
                         "plane: these points are not on one plane", "points on one plane with "
                         "plant.kind: puma560");
  if (erred(ctx, "camera") || erred(ctx, "plant")) return;  // no camera to render with
  RenderConfig render = s.servo().plant.puma560()->camera;
  render.noise_sigma_grey = 0;  // the verdict of the noise-free image, whatever the seed
  const double r = render.dot_radius_m;
  const std::string radius_key = ctx->present("plant.dot_radius_m") ? "plant.dot_radius_m" : at;
  const GoalDots g = RenderedCamera(lens_of(s.camera), render).goal_dots(target.all_points_goal());
  const std::string point = "point " + std::to_string(g.point);
  switch (g.problem) {
    case GoalDots::Problem::kNone: return;
    case GoalDots::Problem::kOverlap:
      return ctx->error_at(radius_key, "dots of radius " + format_number(r) + " m on points " +
                           std::to_string(g.point) + " and " + std::to_string(g.other_point) +
                           ", " + format_number(std::round(g.spacing_m * 1e9) / 1e9) +
                           " m apart, overlap", "plant.dot_radius_m below half the distance of "
                           "the target's closest points");
    case GoalDots::Problem::kOffImage:
      return ctx->error_at(at, "at the goal the dot of " + point + " is not whole on the " +
                           std::to_string(s.camera.image_size_px[0]) + "x" +
                           std::to_string(s.camera.image_size_px[1]) + " image, 1 px clear of "
                           "its edge", "a target whose dots the goal camera sees whole: "
                           "smaller, or farther (target.depth_m)");
    case GoalDots::Problem::kNotFound:
      return ctx->error_at(radius_key, "at the goal the rendered camera does not find one dot "
                           "per point" + (g.point >= 0 ? " (" + point + ")" : std::string()) +
                           ": dots of radius " + format_number(r) + " m merge in the image or "
                           "are too small to segment", "dots some pixels wide and apart at the "
                           "goal (plant.dot_radius_m, the target's size and depth)");
  }
}

// target: one shape key; points in front of the goal camera, apart, not on one line; what
// each study and plant can run (the homography laws: a planar target; the work cell: a planar
// target whose dots it renders apart and whole at the goal).
void validate_target(Context* ctx, Spec* s) {
  TargetSpec& t = s->target;
  const std::pair<const char*, TargetShape> shapes[] = {{"target.square", TargetShape::kGrid},
                                                        {"target.circle", TargetShape::kCircle},
                                                        {"target.points", TargetShape::kPoints}};
  std::string given;
  for (const auto& [key, shape] : shapes) {
    if (!ctx->present(key)) continue;
    if (!given.empty()) {
      ctx->error_at(key, std::string(key) + " and " + given + " both give the target's points",
                    "one of target.square, target.circle, target.points");
      continue;
    }
    given = key;
    t.shape = shape;
  }
  if (given.empty()) {
    // The paper's square on the work cell: its dots found at the goal, as a target's own
    // points are (a radius of 1e-9 m would end every episode in feature_lost). Its overlap and
    // its fit in the image are checked with the plant (check_work_cell_image and _settings).
    if (s->is_servo() && s->servo().plant.is_puma560() && !erred(ctx, "target") &&
        !erred(ctx, "camera") && !erred(ctx, "plant"))
      check_work_cell_target(ctx, *s, first_present(ctx, {"target.half_size_m", "target.depth_m",
                                                          "target"}), target_of(t));
    return;
  }
  if (ctx->present("target.half_size_m"))
    ctx->error_at("target.half_size_m", "target.half_size_m is the paper's square; with " +
                  given + " it is not used", "no target.half_size_m (target.square has its own "
                  "half_size_m)");
  const std::string at = given;
  if (erred(ctx, at)) return;  // a point, a count or a size refused: the rest would follow from it
  const Target target = target_of(t);
  const int n = target.size();
  if (t.shape == TargetShape::kPoints && static_cast<int>(t.points.size()) == n) {
    const TargetPoints P = target.all_points_goal();
    bool bad = false;
    for (int i = 0; i < n && !bad; ++i) {
      const std::string pi = index(at, static_cast<size_t>(i));
      if (!(P(2, i) > 0)) {
        ctx->error_at(pi, "point " + std::to_string(i) + " is at z = " +
                      format_number(std::round(P(2, i) * 1e9) / 1e9) +
                      " m in the goal frame (target.depth_m + z): not in front of the goal camera",
                      "target.depth_m + z > 0 for every point");
        bad = true;
      }
      for (int j = 0; j < i && !bad; ++j)
        if ((P.col(i) - P.col(j)).norm() < 1e-9) {
          ctx->error_at(pi, "point " + std::to_string(i) + " is point " + std::to_string(j) +
                        " again", "distinct points (more than 1e-9 m apart)");
          bad = true;
        }
    }
    if (bad) return;
    // Not all on one line: the centred points span at least a plane.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) c += P.col(i);
    c /= n;
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) S += (P.col(i) - c) * (P.col(i) - c).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
    if (!(es.eigenvalues()(1) > 1e-12 * es.eigenvalues()(2)))
      return ctx->error_at(at, "the points lie on one line", "points that span a plane or space");
  }
  if (!check_goal_image_spread(ctx, *s, at, target)) return;
  if (s->is_servo() && s->servo().plant.is_puma560()) check_work_cell_target(ctx, *s, at, target);
  if (s->is_servo() && !target.planar())
    for (size_t i = 0; i < s->servo().controllers.size(); ++i) {
      const ControllerEntry& e = s->servo().controllers[i];
      if (e.kind == ControllerEntry::Kind::kLaw && needs_planar_target(e.law))
        ctx->error_at(at, "controller '" + e.name + "' (law " + e.law +
                      ") estimates the homography of the target's plane: these points are not "
                      "on one plane", "a planar target, or only ibvs, pcsh and plugin laws");
    }
  if (s->is_homography() && !target.planar())
    ctx->error_at(at, "the homography study needs a planar target: these points are not on one "
                  "plane", "points on one plane");
}

// The servo loop runs targets of any N points (4..64); the options that name a point (2.5D's
// reference point, PC&SH's segment) must name one of this target's, spec-wide and per entry.
void check_point_options(Context* ctx, const Spec& s) {
  const int n = target_of(s.target).size();
  const std::string at = "target has " + std::to_string(n) + " points";
  auto check_points = [&](const std::string& options, const LawOptions& o) {
    const std::string rp = join(options, "reference_point"), ap = join(options, "angle_points");
    if (ctx->present(rp) && o.reference_point >= n)
      ctx->error_at(rp, "point " + std::to_string(o.reference_point) + " is not on the target (the " +
                    at + ")", "a point of the target, 0.." + std::to_string(n - 1));
    for (int p : o.angle_points)
      if (ctx->present(ap) && p >= n) {
        ctx->error_at(ap, "point " + std::to_string(p) + " is not on the target (the " + at + ")",
                      "two different points of the target, 0.." + std::to_string(n - 1));
        break;
      }
  };
  const ServoStudySpec& servo = s.servo();
  check_points("options", servo.options);
  for (size_t i = 0; i < servo.controllers.size(); ++i)
    check_points(join(index("controllers", i), "options"), servo.controllers[i].options);
}

}  // namespace

// The errors that only follow from an unknown kind word (study, plant.kind, task.kind): with
// the word wrong, no kind's keys are judged, so a key of the intended kind is not also "only
// used with" another, a homography study written `study: homograpy` is not also missing
// controllers, and a `kind: random_pse` not also missing magnitudes.
void drop_errors_of_unknown_kinds(Context* ctx) {
  std::map<std::string, bool> word_erred;  // chooser path -> it has an error (asked once each)
  auto unknown = [&](const std::string& chooser) {
    const auto it = word_erred.find(chooser);
    return it != word_erred.end() ? it->second : (word_erred[chooser] = erred(ctx, chooser));
  };
  std::vector<SpecError> kept;
  for (const SpecError& e : ctx->errors) {
    const auto k = ctx->kind_only.find(e.key_path);
    const bool other_kinds_key = k != ctx->kind_only.end() &&
                                 k->second.chooser_path != e.key_path &&
                                 unknown(k->second.chooser_path);
    const bool study_needs = e.key_path == "controllers" && !ctx->present("controllers") &&
                             unknown("study");
    const bool kind_needs = e.key_path == "task.magnitudes" && !ctx->present("task.magnitudes") &&
                            unknown("task.kind");
    if (!other_kinds_key && !study_needs && !kind_needs) kept.push_back(e);
  }
  ctx->errors = std::move(kept);
}

void check_spec(Context* ctx, Spec* s) {
  drop_errors_of_unknown_kinds(ctx);
  // What a study may run together is judged once the study is known.
  if (erred(ctx, "study")) return;
  // The servo study's checks run only on it; the others are every study's.
  const bool servo = s->is_servo();
  if (servo) validate_plant(ctx, s);
  validate_target(ctx, s);
  if (servo) check_point_options(ctx, *s);
  validate_task(ctx, s);
  check_episode_count(ctx, *s);
  check_image_size(ctx, *s);
  if (servo) validate_controllers(ctx, &s->servo());
  check_distortion(ctx, *s);
  check_noise_keys(ctx, *s);
  if (servo) check_gains_given(ctx, s->servo());
  check_task_can_move(ctx, *s);
  if (servo) check_goal_within_excursion(ctx, *s);
  if (servo) check_expectation_selections(ctx, *s);
  if (servo) check_record_selections(ctx, *s);
  if (servo) check_recorded_rows(ctx, *s);
  // The checks that simulate the camera, on an otherwise valid spec.
  if (ctx->errors.empty()) check_goal_on_image(ctx, *s);
  if (ctx->errors.empty()) check_random_poses(ctx, *s);
  if (ctx->errors.empty()) check_listed_starts(ctx, *s);
}

namespace {

// What a spec's random poses depend on, as numbers: the count, the distribution, the lens and
// the target's points (the seed is kept apart: 64 bits).
std::vector<double> pose_draw_inputs(const Spec& s) {
  const Lens lens = lens_of(s.camera);
  const Intrinsics& K = lens.intrinsics();
  const Distortion& d = lens.distortion();
  std::vector<double> in = {static_cast<double>(s.task.count), K.focal_px, K.u0_px, K.v0_px,
                            static_cast<double>(K.width_px), static_cast<double>(K.height_px),
                            d.k1, d.k2, d.p1, d.p2, d.k3};
  const PoseDistribution pd = pose_distribution_of(s.task);
  for (const MagnitudeDistribution& m : {pd.translation_m, pd.rotation_rad})
    in.insert(in.end(), {static_cast<double>(m.kind), m.min, m.max, m.mean, m.sigma});
  const TargetPoints P = target_of(s.target).all_points_goal();
  in.push_back(static_cast<double>(P.cols()));
  in.insert(in.end(), P.data(), P.data() + P.size());
  return in;
}

struct LastDraw {
  std::mutex mutex;
  bool valid = false;
  std::uint64_t seed = 0;
  std::vector<double> inputs;
  RandomPoses poses;
  int draws = 0;
};

LastDraw& last_draw() {
  static LastDraw last;
  return last;
}

RandomPoses draw_poses(const Spec& s) {
  const Lens lens = lens_of(s.camera);
  const Target target = target_of(s.target);
  // The paper's four points keep the fixed-size types the servo loop sees them with.
  const Points3 P4 = target.points_goal();
  const TargetPoints P = target.all_points_goal();
  const bool four = target.size() == kNumPoints;
  return draw_random_poses(pose_distribution_of(s.task), s.task.count,
                           random_pose_seed(s.seed), [&](const Pose& T) {
                             return four ? target_in_view(lens, P4, T) : target_in_view(lens, P, T);
                           });
}

}  // namespace

// random_poses_of (spec_yaml.h). Validation draws the poses (to find a distribution that cannot
// give a start the camera sees), and the run draws them for its episodes and for poses.csv:
// the last draw is kept with what it was drawn from, so that one spec's poses are drawn once
// per process (100 000 poses with redraws take seconds) and a spec that differs in anything
// the draw reads is drawn afresh. The same poses either way: the draw is a function of those
// inputs alone.
RandomPoses draw_spec_poses(const Spec& s) {
  LastDraw& last = last_draw();
  std::vector<double> inputs = pose_draw_inputs(s);
  const std::lock_guard<std::mutex> lock(last.mutex);
  if (!last.valid || last.seed != s.seed || last.inputs != inputs) {
    last.poses = draw_poses(s);
    ++last.draws;
    last.seed = s.seed;
    last.inputs = std::move(inputs);
    last.valid = true;
  }
  return last.poses;
}

int spec_pose_draws() {
  LastDraw& last = last_draw();
  const std::lock_guard<std::mutex> lock(last.mutex);
  return last.draws;
}

}  // namespace vs::spec::detail

namespace vs::spec {

std::array<bool, 6> dofs_the_task_displaces(const Spec& s) { return detail::task_dofs(s); }

}  // namespace vs::spec
