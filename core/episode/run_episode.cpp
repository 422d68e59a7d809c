#include <chrono>
#include <cmath>
#include <optional>

#include "episode/episode.h"
#include "episode/halting.h"

namespace vs {

namespace {

template <int Cols>
Goal make_goal(const Target& target, FeatureSensor& sensor) {
  Goal g;
  const Points3Of<Cols> P = target.points_goal_of<Cols>();
  g.px = sensor.noise_free(P);
  g.z_m = P.row(2).transpose();
  g.normal_goal = target.normal_goal();
  g.distance_m = target.distance_goal_m();
  return g;
}

// Distance from the camera centre to the target plane (metres), camera at T_goal_cam.
double plane_distance(const Target& target, const Pose& T_goal_cam) {
  return target.distance_goal_m() - target.normal_goal().dot(T_goal_cam.t);
}

// The episode's depth estimates (section 3.3, control/depth_estimate.h): the goal's depths and
// plane distance, and those seen from the initial camera pose T_initial.
template <int Cols>
DepthEstimate depth_estimate_of(DepthMode mode, const Goal& goal, const Target& target,
                                const Points3Of<Cols>& P_goal, const Pose& T_initial) {
  return DepthEstimate(mode, goal.z_m, goal.distance_m,
                       DepthsN(points_in_camera(P_goal, T_initial).row(2).transpose()),
                       plane_distance(target, T_initial));
}

// The metrics' side of the loop: each iteration's sample is filled in place (the sensor measures
// into it) and folded into the result once, beside the previous sample. The two samples
// alternate, so nothing is copied from one iteration to the next; what is the same at every
// iteration (the goal features, the principal point) is written once.
template <int Cols>
class MetricRecorder {
 public:
  using Sample = MetricSampleOf<Cols>;

  MetricRecorder(int num_points, const FeaturesOf<Cols>& goal_px,
                 const Eigen::Vector2d& principal_point_px)
      : samples_{Sample(num_points), Sample(num_points)} {
    for (Sample& s : samples_) {
      s.imaged = true;
      s.goal_px = goal_px;
      s.principal_point_px = principal_point_px;
    }
  }

  // This iteration's sample of an imaged target: the caller sets its pose, features and
  // features_found, then records it.
  Sample& current() { return samples_[current_]; }
  // Folds current() into the metrics of `r`; it becomes the previous sample.
  void record(EpisodeResult* r) {
    fold(samples_[current_], r);
    current_ = 1 - current_;
  }
  // The last sample of an episode whose camera no longer images the target: the pose only.
  void record_unimaged(const Pose& T_goal_cam, EpisodeResult* r) {
    Sample unimaged;
    unimaged.T_goal_cam = T_goal_cam;
    fold(unimaged, r);
  }

 private:
  void fold(const Sample& now, EpisodeResult* r) {
    accumulate_metrics(now, has_previous_ ? &samples_[1 - current_] : nullptr, r);
    has_previous_ = true;
  }

  Sample samples_[2];
  int current_ = 0;
  bool has_previous_ = false;
};

// One episode of the loop for the point types of Cols (camera/features.h): the paper's 4 points
// fixed-size, N at run time; the same statements for both.
template <int Cols>
class ServoLoop {
 public:
  ServoLoop(const Episode& ep, const EpisodeSetup& setup, Controller& controller, Plant& plant,
            FeatureSensor& sensor, EpisodeObserver* observer)
      : ep_(ep), setup_(setup), controller_(controller), plant_(plant), sensor_(sensor),
        observer_(observer), t0_(std::chrono::steady_clock::now()), monitor_(setup.halt),
        P_goal_(setup.target.points_goal_of<Cols>()),
        // The goal image is what the camera sees at the goal; the controller gets it noise-free,
        // as a stored reference image would be (after averaging).
        goal_(make_goal<Cols>(setup.target, sensor)), goal_px_(goal_.px),
        metrics_(static_cast<int>(P_goal_.cols()), goal_px_,
                 Eigen::Vector2d(sensor.intrinsics().u0_px, sensor.intrinsics().v0_px)) {}

  EpisodeResult run() {
    controller_.reset(goal_);
    sensor_.reset(ep_.seed);
    if (observer_) observer_->on_start(ep_);

    const StepStatus placed = plant_.reset(ep_.T_goal_cam_initial);
    if (placed == StepStatus::kUnreachable) return finish(Outcome::kUnreachable);
    if (placed != StepStatus::kOk) return finish(Outcome::kNumerical);
    const DepthEstimate depth =
        depth_estimate_of<Cols>(ep_.depth, goal_, setup_.target, P_goal_, plant_.camera());

    st_.episode = &ep_;
    st_.goal_px = goal_.px;
    st_.num_joints = plant_.num_joints();
    for (int k = 0;; ++k)
      if (const std::optional<Outcome> o = iterate(k, depth)) return finish(*o);
  }

 private:
  // Iteration k (0 at the initial pose): measure, record the metrics, check the halting rules,
  // command, move. The outcome when the episode ends here. Inlined into run()'s loop: as a call
  // it costs about 30 instructions an iteration (callgrind).
  [[gnu::always_inline]] std::optional<Outcome> iterate(int k, const DepthEstimate& depth) {
    if (setup_.cancel && setup_.cancel->load(std::memory_order_relaxed)) return Outcome::kNumerical;
    const Pose T = plant_.camera();
    const Points3Of<Cols> P_cam = points_in_camera(P_goal_, T);
    // A point at or behind the camera has no image: end before projecting it. Unlike the other
    // failure rules this one holds at the initial pose too: such a start cannot be servoed.
    if ((P_cam.row(2).array() <= 0.0).any()) {
      res_.iterations = k;
      metrics_.record_unimaged(T, &res_);
      return Outcome::kDepth;
    }
    MetricSampleOf<Cols>& sample = metrics_.current();
    const FeaturesOf<Cols>& truth = sample.true_px;
    const FeaturesOf<Cols>& measured = sample.measured_px;
    const SenseStatus sensed = sensor_.measure(P_cam, &sample.true_px, &sample.measured_px);
    if (observer_) show(k, T, truth, measured);

    // Metrics include the initial pose (section 3.2: "at each iteration"); results files never
    // see NaN or infinity.
    const bool finite = T.R.allFinite() && T.t.allFinite() && truth.allFinite() &&
                        (sensed != SenseStatus::kOk || measured.allFinite());
    res_.iterations = k;
    if (!finite) return halt(Outcome::kNumerical);
    sample.T_goal_cam = T;
    sample.features_found = sensed == SenseStatus::kOk;
    metrics_.record(&res_);  // `sample` is now the previous one, unchanged until the next measure

    if (sensed == SenseStatus::kFeatureLost) return halt(Outcome::kFeatureLost);
    if (auto o = monitor_.check<Cols>(k, measured, goal_px_, P_cam.row(2).transpose(), T.t.norm(),
                                      sensor_.intrinsics()))
      return halt(*o);

    obs_.px = measured;
    obs_.iteration = k;
    obs_.depth = depth.mode();
    obs_.z_hat_m = depth.z_hat_m(DepthsN(P_cam.row(2).transpose()));
    obs_.d_hat_m = depth.d_hat_m();
    Twist tw;
    if (controller_.command(obs_, goal_, &tw) != CommandStatus::kOk || !tw.finite())
      return halt(Outcome::kNumerical);
    if (observer_) {
      st_.twist = tw;
      observer_->on_iteration(st_);
    }

    const StepStatus moved = plant_.apply(tw);
    if (moved == StepStatus::kOk) return std::nullopt;
    res_.iterations = k + 1;
    return moved == StepStatus::kJointLimit ? Outcome::kJointLimit : Outcome::kNumerical;
  }

  // What observers see of iteration k before the command (the twist is zero until commanded).
  void show(int k, const Pose& T, const FeaturesOf<Cols>& truth, const FeaturesOf<Cols>& measured) {
    st_.iteration = k;
    st_.T_goal_cam = T;
    st_.true_px = truth;
    st_.measured_px = measured;
    st_.joints_rad = plant_.joints();
    st_.twist = Twist{};
    st_.mean_error_px = mean_error_px(measured, goal_px_);
  }
  // The episode ends at an iteration observers have seen measured but not commanded.
  Outcome halt(Outcome o) {
    if (observer_) observer_->on_iteration(st_);
    return o;
  }
  EpisodeResult finish(Outcome o) {
    res_.outcome = o;
    res_.wall_us = std::chrono::duration_cast<std::chrono::microseconds>(
                       std::chrono::steady_clock::now() - t0_).count();
    if (observer_) observer_->on_end(ep_, res_);
    return res_;
  }

  const Episode& ep_;
  const EpisodeSetup& setup_;
  Controller& controller_;
  Plant& plant_;
  FeatureSensor& sensor_;
  EpisodeObserver* observer_;
  const std::chrono::steady_clock::time_point t0_;
  EpisodeResult res_;
  HaltMonitor monitor_;
  const Points3Of<Cols> P_goal_;
  const Goal goal_;
  const FeaturesOf<Cols> goal_px_;
  MetricRecorder<Cols> metrics_;
  IterationState st_;
  Observation obs_;
};

thread_local const Episode* t_episode = nullptr;

}  // namespace

EpisodeResult run_episode(const Episode& ep, const EpisodeSetup& setup, Controller& controller,
                          Plant& plant, FeatureSensor& sensor, EpisodeObserver* observer) {
  struct Running {  // restored however the loop ends (a law may throw)
    const Episode* outer = t_episode;
    explicit Running(const Episode* e) { t_episode = e; }
    ~Running() { t_episode = outer; }
  } running(&ep);
  return setup.target.size() == kNumPoints
             ? ServoLoop<kNumPoints>(ep, setup, controller, plant, sensor, observer).run()
             : ServoLoop<Eigen::Dynamic>(ep, setup, controller, plant, sensor, observer).run();
}

const Episode* episode_on_this_thread() { return t_episode; }

Goal episode_goal(const EpisodeSetup& setup, FeatureSensor& sensor) {
  return setup.target.size() == kNumPoints ? make_goal<kNumPoints>(setup.target, sensor)
                                            : make_goal<Eigen::Dynamic>(setup.target, sensor);
}

}  // namespace vs
