// The servo loop: each halting rule and outcome of section 3.2, metrics on hand-computed
// episodes, and IBVS convergence.
#include <gtest/gtest.h>

#include <cmath>

#include "camera/sensor.h"
#include "control/controller.h"
#include "episode/episode.h"
#include "episode/halting.h"
#include "plant/kinematic_plant.h"
#include "scene/task.h"
#include "sweep/gain_tuning.h"

namespace vs {
namespace {

// Commands the same twist every iteration (or NaN), to drive the loop to a chosen outcome.
class ConstantTwist final : public Controller {
 public:
  explicit ConstantTwist(Twist t) : t_(t) {}
  CommandStatus command(const Observation&, const Goal&, Twist* out) override {
    *out = t_;
    return CommandStatus::kOk;
  }

 private:
  Twist t_;
};

EpisodeResult run(Controller& c, const Pose& start, const EpisodeSetup& setup = {},
                  double sigma = 0.0, DepthMode depth = DepthMode::kTrue) {
  KinematicPlant plant;
  IdealCamera cam(Intrinsics{}, sigma);
  Episode ep;
  ep.T_goal_cam_initial = start;
  ep.depth = depth;
  ep.seed = 7;
  return run_episode(ep, setup, c, plant, cam, nullptr);
}

Pose translated(double x, double y, double z) { return Pose{Eigen::Matrix3d::Identity(), {x, y, z}}; }

TEST(Episode, HandComputedTranslationEpisode) {
  // 1 m retreated, advancing 0.25 m per iteration: at the goal after exactly 4 commands.
  ConstantTwist c(Twist{{0, 0, 0.25}, {0, 0, 0}});
  const EpisodeResult r = run(c, translated(0, 0, -1.0));
  EXPECT_EQ(r.outcome, Outcome::kConverged);
  EXPECT_EQ(r.iterations, 4);
  EXPECT_NEAR(r.final_error_px, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.max_camera_distance_m, 1.0);
  EXPECT_DOUBLE_EQ(r.max_camera_rotation_deg, 0.0);
  // Largest image at the goal: corners at 780 * 0.1 * sqrt(2) / 1.4 px.
  EXPECT_NEAR(r.max_feature_radius_px, 780 * 0.1 * std::sqrt(2.0) / 1.4, 1e-9);
}

TEST(Episode, MaxRotationIsTheAxisAngleMagnitude) {
  // Rotating about the optical axis from 60 deg back by 20 deg per iteration.
  ConstantTwist c(Twist{{0, 0, 0}, {0, 0, -20 * M_PI / 180}});
  const EpisodeResult r = run(c, Pose{rotation(Eigen::Vector3d::UnitZ(), M_PI / 3), {0, 0, 0}});
  EXPECT_EQ(r.outcome, Outcome::kConverged);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_NEAR(r.max_camera_rotation_deg, 60.0, 1e-9);
}

TEST(Episode, Timeout) {
  ConstantTwist c(Twist{});  // never moves, but the error is large and constant...
  EpisodeSetup s;
  s.halt.steady_window = 0;  // ...so with the steady rule off it times out
  s.halt.max_iterations = 17;
  const EpisodeResult r = run(c, translated(0.1, 0, 0), s);
  EXPECT_EQ(r.outcome, Outcome::kTimeout);
  EXPECT_EQ(r.iterations, 17);
}

TEST(Episode, SteadyWhenTheErrorStopsChanging) {
  ConstantTwist c(Twist{});
  const EpisodeResult r = run(c, translated(0.1, 0, 0));
  EXPECT_EQ(r.outcome, Outcome::kSteady);
  EXPECT_EQ(r.iterations, 5);  // e_0..e_5 all equal: steady after a window of 5
}

TEST(Episode, Retreat) {
  ConstantTwist c(Twist{{0, 0, -3.0}, {0, 0, 0}});
  const EpisodeResult r = run(c, translated(0.1, 0, 0));
  EXPECT_EQ(r.outcome, Outcome::kRetreat);
  EXPECT_EQ(r.iterations, 4);  // 12 m > 10 m after four commands
}

TEST(Episode, DepthWhenTheCameraPassesThePlane) {
  ConstantTwist c(Twist{{0, 0, 0.5}, {0, 0, 0}});
  const EpisodeResult r = run(c, translated(0, 0, -0.1));
  EXPECT_EQ(r.outcome, Outcome::kDepth);
  EXPECT_EQ(r.iterations, 3);  // z = 1.4 m: the plane is behind the camera
}

TEST(Episode, Excursion) {
  const double dth = 0.1;  // rad about the camera's y axis per iteration
  ConstantTwist c(Twist{{0, 0, 0}, {0, dth, 0}});
  const EpisodeResult r = run(c, translated(0.01, 0, 0));
  // First principles: after k steps the camera is Ry(k dth) at (0.01, 0, 0); a corner
  // (X, Y, Z) seen from it is (c X' - s Z, Y, s X' + c Z) with X' = X - 0.01.
  int expected = -1;
  for (int k = 1; k < 20 && expected < 0; ++k) {
    const double cs = std::cos(k * dth), sn = std::sin(k * dth);
    for (double X : {-0.1, 0.1})
      for (double Y : {-0.1, 0.1}) {
        const double x = cs * (X - 0.01) - sn * 1.4, z = sn * (X - 0.01) + cs * 1.4;
        if (780 * std::hypot(x, Y) / z > 3000 && z > 0) expected = k;
      }
  }
  ASSERT_GT(expected, 0);
  EXPECT_EQ(r.outcome, Outcome::kExcursion);
  EXPECT_EQ(r.iterations, expected);
  EXPECT_GT(r.max_feature_radius_px, 3000);
}

TEST(Episode, FailureRulesSkipTheInitialPoseUnlessAsked) {
  // Task 3 at 80 deg starts with its farthest feature 7549 px out (section 3.1).
  ConstantTwist c(Twist{});
  Task t;
  t.kind = TaskKind::kCameraYRotation;
  const Pose start = initial_camera_pose(t, 80, Target{});
  EpisodeSetup s;
  EXPECT_EQ(run(c, start, s).outcome, Outcome::kExcursion);  // still out at iteration 1
  EXPECT_EQ(run(c, start, s).iterations, 1);
  s.halt.check_initial = true;
  EXPECT_EQ(run(c, start, s).outcome, Outcome::kExcursion);
  EXPECT_EQ(run(c, start, s).iterations, 0);
}

TEST(Episode, NumericalOnNonFiniteTwist) {
  ConstantTwist c(Twist{{NAN, 0, 0}, {0, 0, 0}});
  EXPECT_EQ(run(c, translated(0.1, 0, 0)).outcome, Outcome::kNumerical);
}

TEST(HaltMonitor, RangeAndEndpointReadingsOfTheSteadyRule) {
  // An error that rises then falls back: the endpoint reading (|e_k - e_{k-5}| < 0.1) calls it
  // steady at k = 5; the range reading does not.
  const double errs[] = {10, 12, 14, 13, 11, 10.05, 10.04, 10.03, 10.02, 10.01, 10.0};
  auto first_steady = [&](HaltRules::SteadyRule rule) {
    HaltRules h;
    h.steady_rule = rule;
    HaltMonitor m(h);
    for (int k = 0; k < 11; ++k) {
      Features s = Features::Zero(), g = Features::Zero();
      s.row(0).setConstant(errs[k]);  // every point errs[k] px off: mean error errs[k]
      auto o = m.check(k, s, g, Depths::Constant(1.0), 0.0, Intrinsics{});
      if (o) return *o == Outcome::kSteady ? k : -1;
    }
    return -2;
  };
  EXPECT_EQ(first_steady(HaltRules::SteadyRule::kEndpoints), 5);
  EXPECT_EQ(first_steady(HaltRules::SteadyRule::kRange), 10);
}

TEST(HaltMonitor, ExperimentRuleNeedsEveryPointWithinThreshold) {
  HaltRules h;
  h.converged_on = HaltRules::ErrorNorm::kMax;
  HaltMonitor m(h);
  Features s = Features::Zero(), g = Features::Zero();
  s(0, 0) = 2.0;  // mean error 0.5 px, but one point 2 px off
  EXPECT_FALSE(m.check(0, s, g, Depths::Constant(1.0), 0.0, Intrinsics{}).has_value());
  HaltMonitor mean_rule{HaltRules{}};
  EXPECT_EQ(*mean_rule.check(0, s, g, Depths::Constant(1.0), 0.0, Intrinsics{}), Outcome::kConverged);
}

ControllerOptions ibvs_options(double gain) {
  ControllerOptions o;
  o.gains = Gains::Constant(gain);
  return o;
}

TEST(Ibvs, ConvergesOnEverySingleDofAndASmallGeneralMotion) {
  std::vector<Pose> starts;
  for (int j = 0; j < 6; ++j) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    if (j < 3) v(j) = 0.05;
    else w(j - 3) = 0.1;
    starts.push_back(se3_exp(v, w));
  }
  starts.push_back(se3_exp({0.03, -0.02, 0.05}, {0.05, -0.04, 0.2}));
  for (DepthMode d : {DepthMode::kTrue, DepthMode::kGoal, DepthMode::kInitial}) {
    for (std::size_t i = 0; i < starts.size(); ++i) {
      auto c = make_controller("ibvs", ibvs_options(0.2));
      const EpisodeResult r = run(*c, starts[i], {}, 0.0, d);
      EXPECT_EQ(r.outcome, Outcome::kConverged) << "start " << i << " depth " << depth_name(d);
      EXPECT_LT(r.final_true_error_px, 1.0);
    }
  }
}

TEST(Ibvs, ConstantGoalDepthRetreatsLessThanTrueDepth) {
  // Section 4.5: a constant depth restrains the camera retreat on optical-axis rotation.
  Task t;
  const Pose start = initial_camera_pose(t, 120, Target{});
  auto a = make_controller("ibvs", ibvs_options(0.1));
  auto b = make_controller("ibvs", ibvs_options(0.1));
  const EpisodeResult rt = run(*a, start, {}, 0.0, DepthMode::kTrue);
  const EpisodeResult rg = run(*b, start, {}, 0.0, DepthMode::kGoal);
  EXPECT_EQ(rt.outcome, Outcome::kConverged);
  EXPECT_EQ(rg.outcome, Outcome::kConverged);
  EXPECT_LT(rg.max_camera_distance_m, rt.max_camera_distance_m);
  EXPECT_GT(rt.max_camera_distance_m, 0.3);  // it does retreat
}

TEST(GainTuning, EachDofAloneConvergesInAboutThirtyIterations) {
  ControllerOptions base;
  const auto tuned = tune_gains("ibvs", base, EpisodeSetup{}, GainTuning{});
  for (int j = 0; j < 6; ++j) {
    EXPECT_GT(tuned[j].gain, 0.0) << j;
    EXPECT_LE(tuned[j].iterations, 30) << j;
    EXPECT_GE(tuned[j].iterations, 28) << j;  // the smallest gain that makes it: close to 30
  }
}

}  // namespace
}  // namespace vs

namespace vs {
namespace {

TEST(Episode, CameraInThePlaneEndsAsDepthWithFiniteMetrics) {
  // The camera centre on the target plane: no image can be formed, even at the initial pose.
  ConstantTwist c(Twist{});
  const EpisodeResult r = run(c, translated(0, 0, 1.4));
  EXPECT_EQ(r.outcome, Outcome::kDepth);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_TRUE(std::isfinite(r.final_error_px));
  EXPECT_TRUE(std::isfinite(r.max_feature_radius_px));
}

TEST(GainTuning, EveryRegisteredControllerTunesEveryDof) {
  // Single-DOF tuning holds the other DOFs still, so even the partitioned laws (whose coupling
  // terms move other DOFs) zero a single-DOF error.
  for (const std::string& name : controller_names()) {
    const auto tuned = tune_gains(name, ControllerOptions{}, EpisodeSetup{}, GainTuning{});
    for (int j = 0; j < 6; ++j) {
      EXPECT_GT(tuned[j].gain, 0.0) << name << " dof " << j;
      EXPECT_GE(tuned[j].iterations, 1) << name << " dof " << j;
      EXPECT_LE(tuned[j].iterations, 30) << name << " dof " << j;
    }
  }
}

}  // namespace
}  // namespace vs
