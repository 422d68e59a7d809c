// The partitioned controllers (hvs, 2.5d, kd, pcsh) in closed loop on the paper's simulated
// camera: small errors in every DOF, a degenerate start, and the paper's findings of section 4
// on reduced grids without noise. Gains are explicit (0.15 per DOF and iteration: the paper's
// ~30 iterations to zero a single-DOF error, section 3.4).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "camera/sensor.h"
#include "control/controller.h"
#include "episode/episode.h"
#include "plant/kinematic_plant.h"
#include "scene/task.h"

namespace vs {
namespace {

constexpr double kDeg = M_PI / 180.0;
const char* const kPartitioned[] = {"hvs", "2.5d", "kd", "pcsh"};
const DepthMode kDepths[] = {DepthMode::kTrue, DepthMode::kGoal, DepthMode::kInitial};

// Tracks the camera path: how far it moved along the optical axis and in the image plane.
struct PathTracker final : EpisodeObserver {
  double max_abs_z_m = 0, max_xy_m = 0;
  void on_iteration(const IterationState& s) override {
    max_abs_z_m = std::max(max_abs_z_m, std::abs(s.T_goal_cam.t.z()));
    max_xy_m = std::max(max_xy_m, s.T_goal_cam.t.head<2>().norm());
  }
};

EpisodeResult run(const std::string& name, const Pose& T0, DepthMode depth, double gain = 0.15,
                  PathTracker* tracker = nullptr, ControllerOptions opt = ControllerOptions()) {
  opt.gains = Gains::Constant(gain);
  const std::unique_ptr<Controller> c = make_controller(name, opt);
  EXPECT_NE(c, nullptr) << name;
  if (!c) return {};
  KinematicPlant plant;
  IdealCamera camera(Intrinsics(), 0.0);
  Episode ep;
  ep.controller = name;
  ep.depth = depth;
  ep.T_goal_cam_initial = T0;
  return run_episode(ep, EpisodeSetup{}, *c, plant, camera, tracker);
}

Pose task_pose(TaskKind k, double mag) {
  Task t;
  t.kind = k;
  return initial_camera_pose(t, mag, Target());
}

std::string describe(const std::string& name, double mag, DepthMode d, const EpisodeResult& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s mag %.1f depth %s: %s after %d, err %.3g px, dist %.3g m, rot %.3g deg",
                name.c_str(), mag, depth_name(d), outcome_name(r.outcome), r.iterations,
                r.final_error_px, r.max_camera_distance_m, r.max_camera_rotation_deg);
  return buf;
}

TEST(ControllerRegistry, ListsTheFiveInThePapersOrder) {
  EXPECT_EQ(controller_names(), (std::vector<std::string>{"ibvs", "hvs", "2.5d", "kd", "pcsh"}));
  ControllerOptions bad;
  bad.homography = "ransac";
  EXPECT_EQ(make_controller("hvs", bad), nullptr);
  bad = ControllerOptions();
  bad.angle_points[1] = 0;
  EXPECT_EQ(make_controller("pcsh", bad), nullptr);
}

TEST(ControllerSmallMotion, ZeroesAnErrorInEverySingleDof) {
  for (const char* name : kPartitioned)
    for (int dof = 0; dof < 6; ++dof) {
      Pose T0;
      if (dof < 3)
        T0.t(dof) = 0.05;
      else
        T0.R = rotation(Eigen::Vector3d::Unit(dof - 3), 5 * kDeg);
      for (DepthMode d : kDepths) {
        const EpisodeResult r = run(name, T0, d);
        EXPECT_EQ(r.outcome, Outcome::kConverged) << "dof " << dof << " " << describe(name, 0, d, r);
        EXPECT_LT(r.final_true_error_px, 1.0);
      }
    }
}

TEST(ControllerSmallMotion, ZeroesASmallGeneralMotion) {
  Task t;
  t.kind = TaskKind::kPose;
  t.pose_translation_m = Eigen::Vector3d(0.03, -0.02, 0.05);
  t.pose_theta_u_rad = Eigen::Vector3d(0.05, -0.04, 0.08);
  const Pose T0 = initial_camera_pose(t, 1.0, Target());
  for (const char* name : kPartitioned)
    for (DepthMode d : kDepths) {
      const EpisodeResult r = run(name, T0, d);
      EXPECT_EQ(r.outcome, Outcome::kConverged) << describe(name, 1, d, r);
      EXPECT_LT(r.iterations, 100) << describe(name, 1, d, r);
    }
}

TEST(ControllerSmallMotion, ResetClearsThePreviousNormal) {
  // The same controller object run twice gives the same episode: no state leaks through.
  ControllerOptions opt;
  opt.gains = Gains::Constant(0.15);
  for (const char* name : kPartitioned) {
    const std::unique_ptr<Controller> c = make_controller(name, opt);
    Task t;
    t.kind = TaskKind::kFeatureRotation;
    Episode ep;
    ep.T_goal_cam_initial = initial_camera_pose(t, 30, Target());
    KinematicPlant plant;
    IdealCamera camera(Intrinsics(), 0.0);
    const EpisodeResult a = run_episode(ep, EpisodeSetup{}, *c, plant, camera, nullptr);
    const EpisodeResult b = run_episode(ep, EpisodeSetup{}, *c, plant, camera, nullptr);
    EXPECT_EQ(a.outcome, b.outcome) << name;
    EXPECT_EQ(a.iterations, b.iterations) << name;
    EXPECT_EQ(a.final_error_px, b.final_error_px) << name;
  }
}

TEST(ControllerDegenerate, EdgeOnTargetEndsAsNumerical) {
  // Feature rotation 90 deg: the camera sees the target plane edge-on and the four points are
  // collinear. No homography, no polygon area: outcome numerical, no exception.
  const Pose T0 = task_pose(TaskKind::kFeatureRotation, 90);
  for (const char* name : kPartitioned) {
    EpisodeResult r;
    EXPECT_NO_THROW(r = run(name, T0, DepthMode::kTrue));
    EXPECT_EQ(r.outcome, Outcome::kNumerical) << describe(name, 90, DepthMode::kTrue, r);
    EXPECT_EQ(r.iterations, 0);
  }
}

// --- The paper's findings (section 4), reduced grids, no noise. ---

TEST(ControllerPaper, HvsZeroesOpticalAxisRotationInEveryDepthModeWithoutTranslating) {
  // 4.1 / 4.5: "HVS and PC&SH are able to zero the error for the entire range"; 4.5.2: "HVS,
  // KD and PC&SH experience zero motion for all amounts of rotation".
  for (double mag = 30; mag <= 210; mag += 30)
    for (DepthMode d : kDepths) {
      const EpisodeResult r = run("hvs", task_pose(TaskKind::kOpticalAxisRotation, mag), d);
      EXPECT_EQ(r.outcome, Outcome::kConverged) << describe("hvs", mag, d, r);
      EXPECT_LT(r.max_camera_distance_m, 1e-9) << describe("hvs", mag, d, r);
      // theta u takes the short way: the largest rotation is the initial one.
      EXPECT_NEAR(r.max_camera_rotation_deg, mag <= 180 ? mag : 360 - mag, 1e-6);
    }
}

TEST(ControllerPaper, KdZeroesOpticalAxisRotationAwayFrom180WithoutTranslating) {
  // 4.1.1 / 4.5: "KD is able to reduce the pixel error to zero for all rotations except those
  // extremely close to 180 deg".
  for (double mag : {30.0, 60.0, 90.0, 120.0, 150.0, 170.0, 190.0, 210.0})
    for (DepthMode d : kDepths) {
      const EpisodeResult r = run("kd", task_pose(TaskKind::kOpticalAxisRotation, mag), d);
      EXPECT_EQ(r.outcome, Outcome::kConverged) << describe("kd", mag, d, r);
      EXPECT_LT(r.max_camera_distance_m, 1e-9) << describe("kd", mag, d, r);
    }
  // At 180 deg exactly, the error of each point is radial and the rotational Jacobian sees no
  // rotation in it: KD does not zero the error.
  const EpisodeResult r = run("kd", task_pose(TaskKind::kOpticalAxisRotation, 180), DepthMode::kTrue);
  std::printf("kd at 180 deg: %s\n", describe("kd", 180, DepthMode::kTrue, r).c_str());
  EXPECT_NE(r.outcome, Outcome::kConverged);
}

TEST(ControllerPaper, TwoHalfDTranslatesOnlyInTheImagePlaneFarLessThanIbvsRetreats) {
  // 4.5.2: "the translation performed by 2.5D is exclusively in the xy plane", reaching about
  // 0.225 m at 180 deg, while IBVS retreats (more than 10 m beyond ~165 deg).
  for (double mag : {30.0, 60.0, 90.0, 120.0, 150.0}) {
    PathTracker ibvs_path;
    run("ibvs", task_pose(TaskKind::kOpticalAxisRotation, mag), DepthMode::kTrue, 0.15, &ibvs_path);
    for (DepthMode d : kDepths) {
      PathTracker path;
      const EpisodeResult r =
          run("2.5d", task_pose(TaskKind::kOpticalAxisRotation, mag), d, 0.15, &path);
      std::printf("task1 %5.1f %-7s 2.5d: %s, max xy %.4f m, max |z| %.2g m; ibvs retreat %.4f m\n",
                  mag, depth_name(d), outcome_name(r.outcome), path.max_xy_m, path.max_abs_z_m,
                  ibvs_path.max_abs_z_m);
      EXPECT_EQ(r.outcome, Outcome::kConverged) << describe("2.5d", mag, d, r);
      EXPECT_LT(path.max_abs_z_m, 1e-9) << describe("2.5d", mag, d, r);
      EXPECT_GT(path.max_xy_m, 0.0);
      EXPECT_LT(r.max_camera_distance_m, 0.25 * ibvs_path.max_abs_z_m) << describe("2.5d", mag, d, r);
    }
  }
}

TEST(ControllerPaper, HvsConvergesOnCameraYRotationAndNeverRotatesBeyondTheStart) {
  // 4.7.5: "HVS has no dependence upon the depth estimation, and maximum rotation is simply the
  // initial pose."
  for (double mag = 10; mag <= 80; mag += 10)
    for (DepthMode d : kDepths) {
      const EpisodeResult r = run("hvs", task_pose(TaskKind::kCameraYRotation, mag), d);
      EXPECT_EQ(r.outcome, Outcome::kConverged) << describe("hvs", mag, d, r);
      EXPECT_NEAR(r.max_camera_rotation_deg, mag, 1e-6) << describe("hvs", mag, d, r);
    }
}

TEST(ControllerPaper, KdZeroesCameraYRotationUpToAbout70Degrees) {
  // 4.3.1: "KD is able to zero the error for the longest range, up to almost 75 deg".
  for (double mag = 10; mag <= 70; mag += 10)
    for (DepthMode d : kDepths) {
      const EpisodeResult r = run("kd", task_pose(TaskKind::kCameraYRotation, mag), d);
      EXPECT_EQ(r.outcome, Outcome::kConverged) << describe("kd", mag, d, r);
    }
  // "Up to almost 75 deg": at 75 and 80 deg the farthest feature starts 4056 and 7549 px from the
  // principal point (the start is exempt from the 3000 px rule, halt.check_initial), and one
  // command cannot bring it back inside: excursion after one iteration, in every depth mode (the
  // camera does not translate on this task, so KD's commands do not depend on the depth mode).
  for (double mag : {75.0, 80.0})
    for (DepthMode d : kDepths) {
      const EpisodeResult r = run("kd", task_pose(TaskKind::kCameraYRotation, mag), d);
      EXPECT_EQ(r.outcome, Outcome::kExcursion) << describe("kd", mag, d, r);
      EXPECT_EQ(r.iterations, 1) << describe("kd", mag, d, r);
      EXPECT_NEAR(r.max_feature_radius_px, mag == 75.0 ? 4056 : 7549, 1.0) << describe("kd", mag, d, r);
    }
}

TEST(ControllerPaper, PcshOutcomeClassesOverOpticalAxisRotation) {
  // 4.5: "HVS and PC&SH are able to zero the error for the entire range of rotation" and 4.5.2:
  // "HVS, KD and PC&SH experience zero motion". PC&SH's xy partition is badly conditioned for
  // this small target, so round-off could decide single runs on symmetric starts: the outcome
  // class is judged over the range, with the thresholds of tests/specs/pcsh_task1_outcomes.yaml
  // (every run a success, camera distance below 1e-6 m; measured 39/39 and ~1e-15 m).
  int runs = 0, success = 0, converged = 0;
  double max_dist = 0;
  for (double mag = 30; mag <= 210; mag += 15)
    for (DepthMode d : kDepths) {
      const EpisodeResult r = run("pcsh", task_pose(TaskKind::kOpticalAxisRotation, mag), d);
      ++runs;
      success += is_success(r.outcome);
      converged += r.outcome == Outcome::kConverged;
      max_dist = std::max(max_dist, r.max_camera_distance_m);
      if (!is_success(r.outcome)) std::printf("pcsh task1 %s\n", describe("pcsh", mag, d, r).c_str());
    }
  std::printf("pcsh task1: %d/%d success (%d converged), max camera distance %.3g m\n", success,
              runs, converged, max_dist);
  EXPECT_EQ(success, runs);
  EXPECT_LT(max_dist, 1e-6);  // no retreat: Tz comes from the area, which a rotation keeps
}

}  // namespace
}  // namespace vs
