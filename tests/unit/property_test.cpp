// No crash anywhere on the grid: every registered controller, with each homography
// method, is driven through the real sweep (run_sweep, several threads) from many initial
// poses -- random ones and hostile ones: the target plane edge-on, its points nearly collinear
// in the image, 180 deg rotations (where theta*u and the homography decomposition are
// singular), the camera at, on or behind the plane, very far or very close, and huge pixel
// noise. Whatever happens, each episode must end with one of the outcome words, every field of
// its EpisodeResult must be finite, the results tables must hold no "nan"/"inf", and nothing
// may throw out of the sweep.
//
// The episode loop is the one of section 3.2; a degenerate geometry is the outcome `numerical`
// or a failure rule (depth, retreat, excursion), never garbage in the results.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "camera/sensor.h"
#include "control/controller.h"
#include "episode/episode.h"
#include "episode/outcome.h"
#include "plant/kinematic_plant.h"
#include "results/tables.h"
#include "sweep/sweep.h"

namespace vs {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Start {
  Pose T;        // initial camera pose in the goal frame
  double sigma;  // pixel noise, px
  std::string what;
};

// Camera at position c (goal frame) looking along the goal-frame direction `axis` (the
// optical axis), with `roll` about it.
Pose looking(const Eigen::Vector3d& c, const Eigen::Vector3d& axis, double roll = 0) {
  const Eigen::Vector3d z = axis.normalized();
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z);
  Pose T;
  T.R = q.toRotationMatrix() * rotation(Eigen::Vector3d::UnitZ(), roll);
  T.t = c;
  return T;
}

// The target's plane is z = 1.4 m in the goal frame, its corners at x, y = +-0.1 m.
std::vector<Start> hostile_starts() {
  const double d = 1.4;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  std::vector<Start> s;
  // Edge-on: the camera in the target's plane, looking along it: all four points on one image
  // line (a rank-deficient homography and interaction matrix).
  s.push_back({looking({-1.0, 0, d}, X), 0.0, "edge-on, in the plane"});
  s.push_back({looking({0, -1.0, d}, Y), 0.5, "edge-on from above, noisy"});
  // Nearly edge-on: the points nearly collinear in the image.
  for (double deg : {89.0, 89.9, 89.999})
    s.push_back({Pose{rotation(Y, deg * kDeg), Eigen::Vector3d(-d * std::sin(deg * kDeg), 0,
                                                               d - d * std::cos(deg * kDeg))},
                 0.0, "camera orbited " + std::to_string(deg) + " deg about the target"});
  s.push_back({looking({-1.0, 0, d - 1e-9}, X), 0.0, "grazing the plane"});
  // Half turns: theta*u of a 180 deg rotation has a sign ambiguity; R = diag(-1, -1, 1) is the
  // paper's task-1 singularity for IBVS.
  s.push_back({Pose{rotation(Z, M_PI), {0, 0, 0}}, 0.0, "180 deg about the optical axis"});
  s.push_back({Pose{rotation(Z, M_PI), {0, 0, 0}}, 1.0, "180 deg about the optical axis, noisy"});
  s.push_back({Pose{rotation(X, M_PI), {0, 0, 0}}, 0.0, "180 deg about x: facing away"});
  s.push_back({Pose{rotation(Y, M_PI), {0, 0, 2 * d}}, 0.0, "180 deg about y, behind the plane"});
  s.push_back({Pose{rotation(Eigen::Vector3d(1, 1, 1), M_PI), {0.1, -0.2, 0.3}}, 0.0,
               "180 deg about (1, 1, 1)"});
  s.push_back({Pose{rotation(Z, M_PI - 1e-12), {0, 0, 0}}, 0.0, "just short of 180 deg"});
  // At, on and behind the plane.
  s.push_back({Pose{Eigen::Matrix3d::Identity(), {0, 0, d}}, 0.0, "camera in the plane"});
  s.push_back({Pose{Eigen::Matrix3d::Identity(), {0.1, 0.1, d}}, 0.0, "camera on a corner"});
  s.push_back({Pose{Eigen::Matrix3d::Identity(), {0, 0, d - 1e-6}}, 0.0, "1 um from the plane"});
  s.push_back({Pose{Eigen::Matrix3d::Identity(), {0, 0, d + 0.5}}, 0.0, "behind the plane"});
  s.push_back({Pose{Eigen::Matrix3d::Identity(), {0.05, 0, d - 0.01}}, 0.0,
               "inside the square, 1 cm in front"});
  s.push_back({Pose{rotation(Y, 0.5), {0.3, 0, d + 1}}, 0.0, "behind the plane, turned"});
  // Far and near.
  s.push_back({Pose{Eigen::Matrix3d::Identity(), {0, 0, -1e6}}, 0.0, "a thousand km back"});
  s.push_back({Pose{Eigen::Matrix3d::Identity(), {1e3, -1e3, 0}}, 0.0, "a km to the side"});
  // Huge noise.
  for (double sigma : {1e2, 1e4, 1e8})
    s.push_back({Pose{rotation(Z, 0.5), {0.05, 0, -0.1}}, sigma,
                 "noise sigma " + std::to_string(sigma) + " px"});
  s.push_back({Pose{}, 1e6, "at the goal, sigma 1e6 px"});
  s.push_back({Pose{}, 0.0, "at the goal"});
  return s;
}

std::vector<Start> random_starts(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), angle(0.0, M_PI);
  std::uniform_int_distribution<int> noise(0, 3);
  const double sigmas[] = {0.0, 0.5, 5.0, 50.0};
  std::vector<Start> s;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    if (axis.norm() < 1e-3) axis = Eigen::Vector3d::UnitZ();
    Pose T{rotation(axis, angle(rng)), Eigen::Vector3d(u(rng), u(rng), 1.6 * u(rng))};
    s.push_back({T, sigmas[noise(rng)], "random " + std::to_string(i)});
  }
  return s;
}

// A sweep of every controller over `starts` (cycling the depth modes), with one homography
// method, built as make_plan would build it.
SweepPlan plan_for(const std::vector<Start>& starts, const std::string& homography) {
  SweepPlan plan;
  plan.setup.episode.target = Target{};
  plan.setup.episode.halt = HaltRules{};
  const Intrinsics K;
  for (const std::string& c : controller_names()) {
    ControllerOptions o;
    o.intrinsics = K;
    o.homography = homography;
    o.gains = Gains::Constant(0.1);
    plan.setup.controllers[c] = {c, o, [c](const ControllerOptions& opt, std::string* why) {
                                   return make_controller(c, opt, why);
                                 }};
  }
  plan.setup.make_plant = [] { return std::make_unique<KinematicPlant>(); };
  plan.setup.make_sensor = [K](double sigma) { return std::make_unique<IdealCamera>(K, sigma); };
  const DepthMode depths[] = {DepthMode::kTrue, DepthMode::kGoal, DepthMode::kInitial};
  std::int64_t id = 0;
  for (const std::string& c : controller_names())
    for (std::size_t i = 0; i < starts.size(); ++i) {
      Episode ep;
      ep.id = id++;
      ep.controller = c;
      ep.task = "pose";
      ep.magnitude = static_cast<double>(i);  // the start's index: one cell per start
      ep.depth = depths[i % 3];
      ep.sigma_px = starts[i].sigma;
      ep.seed = 1000 + i;
      ep.T_goal_cam_initial = starts[i].T;
      ep.record = true;  // trajectories are results files too
      plan.episodes.push_back(ep);
    }
  return plan;
}

bool finite_result(const EpisodeResult& r) {
  return std::isfinite(r.final_error_px) && std::isfinite(r.final_true_error_px) &&
         std::isfinite(r.max_feature_radius_px) && std::isfinite(r.max_camera_distance_m) &&
         std::isfinite(r.max_camera_rotation_deg);
}

bool has_non_finite_word(const std::string& csv) {
  for (const char* w : {"nan", "inf"})
    if (csv.find(w) != std::string::npos) return true;
  return false;
}

class GridProperty : public ::testing::TestWithParam<std::string> {};

TEST_P(GridProperty, EveryControllerEndsCleanlyFromEveryStart) {
  const std::string homography = GetParam();
  std::vector<Start> starts = hostile_starts();
  const std::vector<Start> random = random_starts(300, 20030901);
  starts.insert(starts.end(), random.begin(), random.end());
  const SweepPlan plan = plan_for(starts, homography);
  ASSERT_FALSE(plan.episodes.empty());

  SweepRunOptions ro;
  ro.threads = 2;
  SweepOutput out;
  ASSERT_NO_THROW(out = run_sweep(plan, ro));
  ASSERT_EQ(out.done, static_cast<std::int64_t>(plan.episodes.size()));
  EXPECT_FALSE(out.interrupted);

  const int limit = plan.setup.episode.halt.max_iterations;
  for (const Episode& ep : plan.episodes) {
    const EpisodeResult& r = out.results[ep.id];
    const std::string where = ep.controller + " (" + homography + ", depth " +
                              depth_name(ep.depth) + ") from " +
                              starts[static_cast<std::size_t>(ep.magnitude)].what;
    Outcome back;
    EXPECT_TRUE(parse_outcome(outcome_name(r.outcome), &back) && back == r.outcome) << where;
    EXPECT_TRUE(finite_result(r)) << where << ": outcome " << outcome_name(r.outcome)
                                  << ", final_error_px " << r.final_error_px
                                  << ", final_true_error_px " << r.final_true_error_px
                                  << ", max_feature_radius_px " << r.max_feature_radius_px
                                  << ", max_camera_distance_m " << r.max_camera_distance_m
                                  << ", max_camera_rotation_deg " << r.max_camera_rotation_deg;
    EXPECT_LE(r.iterations, limit) << where;
    // The recorded trajectory is the iterations counted: one row per iteration from 0, plus the
    // row of the iteration that halted when the episode ended on what it sensed there.
    const auto traj = out.trajectories.find(ep.id);
    ASSERT_NE(traj, out.trajectories.end()) << where;
    const Trajectory& rows = traj->second;
    EXPECT_TRUE(rows.size() == static_cast<std::size_t>(r.iterations) ||
                rows.size() == static_cast<std::size_t>(r.iterations) + 1)
        << where << ": " << rows.size() << " rows for " << r.iterations << " iterations ("
        << outcome_name(r.outcome) << ")";
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (rows[i].iteration != static_cast<int>(i)) {
        ADD_FAILURE() << where << ": row " << i << " is iteration " << rows[i].iteration;
        break;
      }
    // Success means the error is below the thresholds, not a NaN that compared false.
    if (is_success(r.outcome)) {
      EXPECT_LT(r.final_error_px, 1e6) << where;
    }
  }

  // What reaches the results files.
  std::ostringstream eps, sum;
  write_episodes_csv(eps, plan.episodes, out.results, nullptr);
  write_summary_csv(sum, plan.episodes, out.results, nullptr);
  EXPECT_FALSE(has_non_finite_word(eps.str())) << eps.str();
  EXPECT_FALSE(has_non_finite_word(sum.str())) << sum.str();
  ASSERT_EQ(out.trajectories.size(), plan.episodes.size());
  for (const auto& [id, traj] : out.trajectories) {
    std::ostringstream t;
    write_trajectory_csv(t, traj);
    EXPECT_FALSE(has_non_finite_word(t.str()))
        << plan.episodes[id].controller << " (" << homography << ") from "
        << starts[static_cast<std::size_t>(plan.episodes[id].magnitude)].what << ":\n"
        << t.str().substr(0, 2000);
  }
}

// Each homography estimator (ControllerOptions::homography); controllers that estimate none
// run the same episodes three times, which costs little.
INSTANTIATE_TEST_SUITE_P(Homography, GridProperty,
                         ::testing::Values("linear", "refined", "opencv"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace vs
