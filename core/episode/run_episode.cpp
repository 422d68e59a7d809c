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

// The loop for the point types of Cols (camera/features.h): the paper's 4 points fixed-size,
// N at run time; the same statements for both.
template <int Cols>
EpisodeResult run_episode_of(const Episode& ep, const EpisodeSetup& setup, Controller& controller,
                             Plant& plant, FeatureSensor& sensor, EpisodeObserver* observer) {
  using MetricSample = MetricSampleOf<Cols>;
  const auto t0 = std::chrono::steady_clock::now();
  EpisodeResult res;
  HaltMonitor monitor(setup.halt);
  const Points3Of<Cols> P_goal = setup.target.points_goal_of<Cols>();

  // The goal image is what the camera sees at the goal; the controller gets it noise-free,
  // as a stored reference image would be (after averaging).
  const Goal goal = make_goal<Cols>(setup.target, sensor);
  const FeaturesOf<Cols> goal_px = goal.px;
  controller.reset(goal);
  sensor.reset(ep.seed);
  if (observer) observer->on_start(ep);

  auto finish = [&](Outcome o) {
    res.outcome = o;
    res.wall_us = std::chrono::duration_cast<std::chrono::microseconds>(
                      std::chrono::steady_clock::now() - t0).count();
    if (observer) observer->on_end(ep, res);
    return res;
  };

  const StepStatus placed = plant.reset(ep.T_goal_cam_initial);
  if (placed == StepStatus::kUnreachable) return finish(Outcome::kUnreachable);
  if (placed != StepStatus::kOk) return finish(Outcome::kNumerical);

  const Pose T_initial = plant.camera();
  const DepthEstimate depth(ep.depth, goal.z_m, goal.distance_m,
                            DepthsN(points_in_camera(P_goal, T_initial).row(2).transpose()),
                            plane_distance(setup.target, T_initial));

  const Eigen::Vector2d principal_point(sensor.intrinsics().u0_px, sensor.intrinsics().v0_px);
  std::optional<MetricSample> previous;  // the last sample accumulated
  auto record = [&](const MetricSample& sample) {
    accumulate_metrics(sample, previous ? &*previous : nullptr, &res);
    previous = sample;
  };

  IterationState st;
  st.episode = &ep;
  st.goal_px = goal.px;
  st.num_joints = plant.num_joints();

  Observation obs;
  for (int k = 0;; ++k) {
    if (setup.cancel && setup.cancel->load(std::memory_order_relaxed)) return finish(Outcome::kNumerical);
    const Pose T = plant.camera();
    const Points3Of<Cols> P_cam = points_in_camera(P_goal, T);
    // A point at or behind the camera has no image: end before projecting it. Unlike the other
    // failure rules this one holds at the initial pose too: such a start cannot be servoed.
    if ((P_cam.row(2).array() <= 0.0).any()) {
      res.iterations = k;
      MetricSample unimaged;
      unimaged.T_goal_cam = T;
      record(unimaged);
      return finish(Outcome::kDepth);
    }
    FeaturesOf<Cols> truth, measured;
    const SenseStatus sensed = sensor.measure(P_cam, &truth, &measured);

    if (observer) {
      st.iteration = k;
      st.T_goal_cam = T;
      st.true_px = truth;
      st.measured_px = measured;
      st.joints_rad = plant.joints();
      st.twist = Twist{};
      st.mean_error_px = mean_error_px(measured, goal_px);
    }

    // Metrics include the initial pose (section 3.2: "at each iteration"); results files never
    // see NaN or infinity.
    const bool finite = T.R.allFinite() && T.t.allFinite() && truth.allFinite() &&
                        (sensed != SenseStatus::kOk || measured.allFinite());
    res.iterations = k;
    if (finite) {
      MetricSample sample;
      sample.T_goal_cam = T;
      sample.imaged = true;
      sample.features_found = sensed == SenseStatus::kOk;
      sample.measured_px = measured;
      sample.true_px = truth;
      sample.goal_px = goal_px;
      sample.principal_point_px = principal_point;
      record(sample);
    }

    auto halt = [&](Outcome o) {
      if (observer) observer->on_iteration(st);
      return finish(o);
    };
    if (!finite) return halt(Outcome::kNumerical);
    if (sensed == SenseStatus::kFeatureLost) return halt(Outcome::kFeatureLost);

    if (auto o = monitor.check<Cols>(k, measured, goal_px, P_cam.row(2).transpose(), T.t.norm(),
                                     sensor.intrinsics()))
      return halt(*o);

    obs.px = measured;
    obs.iteration = k;
    obs.depth = depth.mode();
    obs.z_hat_m = depth.z_hat_m(DepthsN(P_cam.row(2).transpose()));  // section 3.3 (control/depth_estimate.h)
    obs.d_hat_m = depth.d_hat_m();

    Twist tw;
    if (controller.command(obs, goal, &tw) != CommandStatus::kOk || !tw.finite())
      return halt(Outcome::kNumerical);
    if (observer) {
      st.twist = tw;
      observer->on_iteration(st);
    }

    const StepStatus moved = plant.apply(tw);
    if (moved == StepStatus::kJointLimit) {
      res.iterations = k + 1;
      return finish(Outcome::kJointLimit);
    }
    if (moved != StepStatus::kOk) {
      res.iterations = k + 1;
      return finish(Outcome::kNumerical);
    }
  }
}

}  // namespace

EpisodeResult run_episode(const Episode& ep, const EpisodeSetup& setup, Controller& controller,
                          Plant& plant, FeatureSensor& sensor, EpisodeObserver* observer) {
  return setup.target.size() == kNumPoints
             ? run_episode_of<kNumPoints>(ep, setup, controller, plant, sensor, observer)
             : run_episode_of<Eigen::Dynamic>(ep, setup, controller, plant, sensor, observer);
}

}  // namespace vs
