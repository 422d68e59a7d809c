// The depth estimate of each mode (control/depth_estimate.h) and what each law does with it,
// on starts where the modes must differ: task 2 at +-1 m (the camera 0.4 m or 2.4 m from the
// plane, the goal at 1.4 m) and task 3 at 50 deg for 2.5D. Expected values come from the
// geometry (exact depths, the camera's true position) and from finite differences of the
// projection, not from the laws' own formulas.
#include <gtest/gtest.h>

#include <Eigen/QR>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "camera/pixel_noise.h"
#include "camera/sensor.h"
#include "control/controller.h"
#include "control/depth_estimate.h"
#include "episode/episode.h"
#include "geometry/pose.h"
#include "plant/kinematic_plant.h"
#include "scene/task.h"

namespace vs {
namespace {

constexpr double kGain = 0.15;
const DepthMode kModes[] = {DepthMode::kTrue, DepthMode::kGoal, DepthMode::kInitial};

Pose task_pose(TaskKind k, double mag) {
  Task t;
  t.kind = k;
  return initial_camera_pose(t, mag, Target());
}

Depths depths_at(const Pose& T) {
  return points_in_camera(Target().points_goal(), T).row(2).transpose();
}

double plane_distance_at(const Pose& T) {
  const Target tg;
  return tg.distance_goal_m() - tg.normal_goal().dot(T.t);
}

Goal goal_of() {
  const Target tg;
  const Intrinsics K;
  Goal g;
  const Points3 P = tg.points_goal();
  for (int i = 0; i < kNumPoints; ++i) g.px.col(i) = K.project(P.col(i));
  g.z_m = P.row(2).transpose();
  g.normal_goal = tg.normal_goal();
  g.distance_m = tg.distance_goal_m();
  return g;
}

// The estimate as run_episode builds it: initial values from T0, current from T.
DepthEstimate estimate_of(DepthMode mode, const Pose& T0) {
  const Goal g = goal_of();
  return DepthEstimate(mode, g.z_m, g.distance_m, depths_at(T0), plane_distance_at(T0));
}

// The first command of `law` with the camera at T (noise-free), the episode having started at T0.
Twist command_at(const std::string& law, DepthMode mode, const Pose& T, const Pose& T0,
                 ControllerOptions opt = ControllerOptions()) {
  opt.gains = Gains::Constant(kGain);
  const std::unique_ptr<Controller> c = make_controller(law, opt);
  EXPECT_NE(c, nullptr) << law;
  const Goal g = goal_of();
  c->reset(g);
  const Points3 P = points_in_camera(Target().points_goal(), T);
  Observation obs;
  for (int i = 0; i < kNumPoints; ++i) obs.px.col(i) = Intrinsics().project(P.col(i));
  const DepthEstimate d = estimate_of(mode, T0);
  obs.depth = d.mode();
  obs.z_hat_m = d.z_hat_m(depths_at(T));
  obs.d_hat_m = d.d_hat_m();
  obs.iteration = 0;
  Twist tw;
  EXPECT_EQ(c->command(obs, g, &tw), CommandStatus::kOk) << law << " " << depth_name(mode);
  return tw;
}

EpisodeResult episode(const std::string& law, DepthMode mode, const Pose& T0,
                      ControllerOptions opt = ControllerOptions()) {
  opt.gains = Gains::Constant(kGain);
  const std::unique_ptr<Controller> c = make_controller(law, opt);
  KinematicPlant plant;
  IdealCamera camera(Intrinsics(), 0.0);
  Episode ep;
  ep.controller = law;
  ep.depth = mode;
  ep.T_goal_cam_initial = T0;
  return run_episode(ep, EpisodeSetup{}, *c, plant, camera, nullptr);
}

// Normalized image coordinates of camera-frame points.
Eigen::Matrix<double, 2, kNumPoints> normalized(const Points3& P) {
  return P.topRows<2>().array().rowwise() / P.row(2).array();
}

// d/dt of the normalized image of camera-frame points P when the camera moves by the twist
// (v, w), by a central difference of the projection under the plant's motion T <- T exp(eps xi).
Eigen::Matrix<double, 2 * kNumPoints, 1> image_motion(const Points3& P, const Eigen::Vector3d& v,
                                                      const Eigen::Vector3d& w) {
  const double h = 1e-6;
  const Pose Tp = se3_exp(h * v, h * w), Tm = se3_exp(-h * v, -h * w);
  const Eigen::Matrix<double, 2, kNumPoints> d =
      (normalized(points_in_camera(P, Tp)) - normalized(points_in_camera(P, Tm))) / (2 * h);
  return Eigen::Map<const Eigen::Matrix<double, 2 * kNumPoints, 1>>(d.data());
}

TEST(DepthEstimate, EachModeGivesTheTablesNumbers) {
  // Camera at +0.5 m, the episode started at +1 m: every mode's numbers differ.
  const Pose T = task_pose(TaskKind::kOpticalAxisTranslation, 0.5);
  const Pose T0 = task_pose(TaskKind::kOpticalAxisTranslation, 1.0);
  const Depths z_now = depths_at(T);
  const DepthEstimate t = estimate_of(DepthMode::kTrue, T0), g = estimate_of(DepthMode::kGoal, T0),
                      i = estimate_of(DepthMode::kInitial, T0);
  EXPECT_TRUE(t.z_hat_m(z_now).isApprox(Depths::Constant(0.9), 1e-12));
  EXPECT_TRUE(g.z_hat_m(z_now).isApprox(Depths::Constant(1.4), 1e-12));
  EXPECT_TRUE(i.z_hat_m(z_now).isApprox(Depths::Constant(0.4), 1e-12));
  // d^ estimates d*, the goal view's plane distance (the homography gives t/d*): exact in the
  // true mode, so true and goal agree; the initial mode's constant is the initial distance.
  EXPECT_NEAR(t.d_hat_m(), 1.4, 1e-12);
  EXPECT_NEAR(g.d_hat_m(), 1.4, 1e-12);
  EXPECT_NEAR(i.d_hat_m(), 0.4, 1e-12);
}

TEST(DepthEstimateLaw, HvsAndKdTranslateByTheTruePositionWithDStar) {
  // Task 2, R = I: T = d^ t is the camera's true position when d^ = d* (true, goal), so the
  // first command is v = -Gamma t_goal_cam; the initial mode scales it by d0 / d*.
  for (const char* law : {"hvs", "kd"})
    for (double tz : {-1.0, 1.0}) {
      const Pose T0 = task_pose(TaskKind::kOpticalAxisTranslation, tz);
      for (DepthMode m : kModes) {
        const Twist tw = command_at(law, m, T0, T0);
        const double scale = m == DepthMode::kInitial ? (1.4 - tz) / 1.4 : 1.0;
        EXPECT_NEAR(tw.v.z(), -kGain * scale * tz, 1e-9) << law << " " << tz << " " << depth_name(m);
        EXPECT_NEAR(tw.v.head<2>().norm(), 0.0, 1e-9) << law;
        EXPECT_NEAR(tw.w.norm(), 0.0, 1e-9) << law;
      }
    }
}

TEST(DepthEstimateLaw, HvsAndKdIterationsOnTask2FollowTheGeometricDecay) {
  // With d^ = d* the camera's distance to the goal decays as (1 - Gamma)^k along z, and the mean
  // error of the centred square at distance tz from the goal is 78.8 px * |tz| / (1.4 - tz)
  // (78.8 px = 780 x 0.1 sqrt 2 / 1.4): the iteration count is where that drops below 1 px, the
  // same for -1 and +1 m up to the one-iteration asymmetry of that formula. With the initial
  // distance d0 the decay is (1 - Gamma d0 / d*)^k: fewer iterations advancing, more retreating.
  const double r_goal = 780.0 * 0.1 * std::sqrt(2.0) / 1.4;
  auto predicted = [&](double tz0, double rate) {
    double tz = tz0;
    int k = 0;
    while (r_goal * std::abs(tz) / (1.4 - tz) >= 1.0) {
      tz *= 1.0 - rate;
      ++k;
    }
    return k;
  };
  for (const char* law : {"hvs", "kd"})
    for (double tz : {-1.0, 1.0}) {
      const Pose T0 = task_pose(TaskKind::kOpticalAxisTranslation, tz);
      const EpisodeResult t = episode(law, DepthMode::kTrue, T0);
      const EpisodeResult g = episode(law, DepthMode::kGoal, T0);
      const EpisodeResult i = episode(law, DepthMode::kInitial, T0);
      EXPECT_EQ(t.outcome, Outcome::kConverged) << law << " " << tz;
      EXPECT_EQ(t.iterations, predicted(tz, kGain)) << law << " " << tz;
      EXPECT_EQ(g.iterations, t.iterations) << law << " " << tz;
      EXPECT_EQ(i.outcome, Outcome::kConverged) << law << " " << tz;
      EXPECT_EQ(i.iterations, predicted(tz, kGain * (1.4 - tz) / 1.4)) << law << " " << tz;
    }
}

TEST(DepthEstimateLaw, IbvsTranslationScalesWithTheCommonDepthEstimate) {
  // All four points share one depth on task 2, so the least-squares solution of eq. (7) has v/Z^
  // and w independent of Z^: v scales with the estimate, Z*/Z against the true mode.
  for (double tz : {-1.0, 1.0}) {
    const Pose T0 = task_pose(TaskKind::kOpticalAxisTranslation, tz);
    const Twist t = command_at("ibvs", DepthMode::kTrue, T0, T0);
    const Twist g = command_at("ibvs", DepthMode::kGoal, T0, T0);
    const Twist i = command_at("ibvs", DepthMode::kInitial, T0, T0);
    EXPECT_LT(t.v.z() * tz, 0.0) << "moves toward the goal";
    EXPECT_NEAR(g.v.z() / t.v.z(), 1.4 / (1.4 - tz), 1e-9) << tz;
    EXPECT_NEAR(i.v.z(), t.v.z(), 1e-12) << tz;  // at the initial pose the initial depth is exact
    EXPECT_NEAR(g.w.norm(), 0.0, 1e-12);
  }
  // Later in the episode the initial depth is a constant: camera at +0.5 m, started at +1 m.
  const Pose T = task_pose(TaskKind::kOpticalAxisTranslation, 0.5);
  const Pose T0 = task_pose(TaskKind::kOpticalAxisTranslation, 1.0);
  EXPECT_NEAR(command_at("ibvs", DepthMode::kInitial, T, T0).v.z() /
                  command_at("ibvs", DepthMode::kTrue, T, T0).v.z(),
              0.4 / 0.9, 1e-9);
}

TEST(DepthEstimateLaw, PcshOpticalAxisIsImmuneToTheDepthMode) {
  // 4.6: "PC&SH does not use depth estimation when calculating translation along the optical
  // axis": Tz comes from the area (eq. 15), the same in every mode.
  for (double tz : {-1.0, 1.0}) {
    const Pose T0 = task_pose(TaskKind::kOpticalAxisTranslation, tz);
    const Pose T = task_pose(TaskKind::kOpticalAxisTranslation, tz / 2);
    const Twist t = command_at("pcsh", DepthMode::kTrue, T, T0);
    for (DepthMode m : {DepthMode::kGoal, DepthMode::kInitial}) {
      const Twist o = command_at("pcsh", m, T, T0);
      EXPECT_EQ(o.v.z(), t.v.z()) << depth_name(m);
      EXPECT_NEAR((o.v - t.v).norm() + (o.w - t.w).norm(), 0.0, 1e-12) << depth_name(m);
    }
    // ln(sigma*/sigma) with sigma proportional to 1 / depth: Gamma ln((1.4 - tz/2) / 1.4).
    EXPECT_NEAR(t.v.z(), kGain * std::log((1.4 - tz / 2) / 1.4), 1e-9);
  }
  // Off the optical axis the xy partition (eq. 17) uses the per-point depths: task 3 at 50 deg.
  const Pose T = task_pose(TaskKind::kCameraYRotation, 50);
  EXPECT_GT((command_at("pcsh", DepthMode::kTrue, T, T).v -
             command_at("pcsh", DepthMode::kGoal, T, T).v).norm(), 1e-3);
}

TEST(DepthEstimateLaw, KdRotationCompensatesTheMotionOfPointsAtTheEstimatedDepths) {
  // Eq. (13): w = J_w^+ (-Gamma e - J_v v), J_v v the image motion that v causes for points at
  // the mode's depths. Checked by finite differences: the true mode's J_v v is the motion of the
  // real points; the goal mode's that of points on the same rays at the goal depths Z*.
  const Pose T = task_pose(TaskKind::kFeatureRotation, 30);
  const Points3 P = points_in_camera(Target().points_goal(), T);
  const Goal g = goal_of();
  const Eigen::Matrix<double, 2, kNumPoints> xy = normalized(P);
  Eigen::Matrix<double, 2, kNumPoints> xy_goal;
  for (int i = 0; i < kNumPoints; ++i) xy_goal.col(i) = Intrinsics().normalize(g.px.col(i));
  const Eigen::Matrix<double, 2, kNumPoints> e2 = xy - xy_goal;
  const Eigen::Matrix<double, 2 * kNumPoints, 1> e =
      Eigen::Map<const Eigen::Matrix<double, 2 * kNumPoints, 1>>(e2.data());
  Eigen::Matrix<double, 2 * kNumPoints, 3> Jw;
  for (int k = 0; k < 3; ++k)
    Jw.col(k) = image_motion(P, Eigen::Vector3d::Zero(), Eigen::Vector3d::Unit(k));
  const auto Jw_pinv = Jw.completeOrthogonalDecomposition();

  for (DepthMode m : {DepthMode::kTrue, DepthMode::kGoal}) {
    const Twist tw = command_at("kd", m, T, T);
    Points3 Pm = P;  // the points the mode believes in
    if (m == DepthMode::kGoal)
      for (int i = 0; i < kNumPoints; ++i) Pm.col(i) = Eigen::Vector3d(xy(0, i), xy(1, i), 1.0) * g.z_m(i);
    const Eigen::Vector3d w_expected =
        Jw_pinv.solve(Eigen::Matrix<double, 2 * kNumPoints, 1>(-kGain * e -
                                                              image_motion(Pm, tw.v, Eigen::Vector3d::Zero())));
    EXPECT_NEAR((tw.w - w_expected).norm(), 0.0, 1e-6 * w_expected.norm()) << depth_name(m);
  }
  const Twist t = command_at("kd", DepthMode::kTrue, T, T), gl = command_at("kd", DepthMode::kGoal, T, T);
  EXPECT_NEAR((t.v - gl.v).norm(), 0.0, 1e-12);  // d^ = d* in both
  EXPECT_GT((t.w - gl.w).norm(), 1e-3 * t.w.norm());
  // jv_depth: homography models the depths as d^ rho_i / (n^T m*_i): exact with d^ = d*, so it
  // matches the true mode, and d^ then cancels: goal and true coincide.
  ControllerOptions h;
  h.jv_depth = "homography";
  const Twist th = command_at("kd", DepthMode::kTrue, T, T, h), gh = command_at("kd", DepthMode::kGoal, T, T, h);
  EXPECT_NEAR((th.w - t.w).norm(), 0.0, 1e-9);
  EXPECT_NEAR((gh.w - th.w).norm(), 0.0, 1e-12);
}

TEST(DepthEstimateLaw, TwoHalfDTrueModeDrivesItsReferencePointExactly) {
  // Eqs. (10)-(11) with the exact depth: under the commanded twist the reference point's
  // (x, y, log Z) move as -Gamma (x - x*, y - y*, log Z/Z*). Checked by finite differences of the
  // projection at task 3, 50 deg.
  const Pose T = task_pose(TaskKind::kCameraYRotation, 50);
  const Points3 P = points_in_camera(Target().points_goal(), T);
  const Goal g = goal_of();
  const Twist tw = command_at("2.5d", DepthMode::kTrue, T, T);
  auto e_v = [&](const Points3& Q) {
    return Eigen::Vector3d(Q(0, 0) / Q(2, 0) - g.px(0, 0) / 780.0, Q(1, 0) / Q(2, 0) - g.px(1, 0) / 780.0,
                           std::log(Q(2, 0) / g.z_m(0)));
  };
  const double h = 1e-6;
  const Eigen::Vector3d de =
      (e_v(points_in_camera(P, se3_exp(h * tw.v, h * tw.w))) -
       e_v(points_in_camera(P, se3_exp(-h * tw.v, -h * tw.w)))) / (2 * h);
  EXPECT_NEAR((de + kGain * e_v(P)).norm(), 0.0, 1e-6 * e_v(P).norm());
}

TEST(DepthEstimateLaw, TwoHalfDConstantModesUseTheReferencePointsConstantDepth) {
  // Task 3 at 40 deg, started at 50: v is linear in Z^ (w does not depend on it), so against the
  // true mode's exact depth Z the goal mode's v is scaled by Z*/Z and the initial mode's by Z0/Z.
  const Pose T = task_pose(TaskKind::kCameraYRotation, 40), T0 = task_pose(TaskKind::kCameraYRotation, 50);
  const double Z = depths_at(T)(0), Z0 = depths_at(T0)(0), Zs = 1.4;
  ASSERT_GT(std::abs(Z - Zs), 0.05);
  ASSERT_GT(std::abs(Z0 - Z), 0.05);
  const Twist t = command_at("2.5d", DepthMode::kTrue, T, T0);
  const Twist gl = command_at("2.5d", DepthMode::kGoal, T, T0);
  const Twist i = command_at("2.5d", DepthMode::kInitial, T, T0);
  EXPECT_NEAR((gl.w - t.w).norm(), 0.0, 1e-12);
  EXPECT_NEAR((gl.v - t.v * (Zs / Z)).norm(), 0.0, 1e-9 * t.v.norm());
  EXPECT_NEAR((i.v - t.v * (Z0 / Z)).norm(), 0.0, 1e-9 * t.v.norm());
  // constant_depth: distance keeps the measured rho and replaces only d^*: goal = true, and
  // initial scales by d0 / d*.
  ControllerOptions o;
  o.constant_depth = "distance";
  const Twist gd = command_at("2.5d", DepthMode::kGoal, T, T0, o);
  const Twist id = command_at("2.5d", DepthMode::kInitial, T, T0, o);
  EXPECT_NEAR((gd.v - t.v).norm(), 0.0, 1e-12);
  EXPECT_NEAR((id.v - t.v * (plane_distance_at(T0) / 1.4)).norm(), 0.0, 1e-9 * t.v.norm());
}

TEST(DepthEstimateLaw, TwoHalfDModesDifferOnTask3At50Degrees) {
  // 4.7: constant depth "causes it to fail about 20 deg sooner", "an enormous spike, around 50
  // deg when using goal depth": the three modes give three different episodes.
  const Pose T0 = task_pose(TaskKind::kCameraYRotation, 50);
  const EpisodeResult t = episode("2.5d", DepthMode::kTrue, T0);
  const EpisodeResult g = episode("2.5d", DepthMode::kGoal, T0);
  const EpisodeResult i = episode("2.5d", DepthMode::kInitial, T0);
  for (const EpisodeResult* r : {&t, &g, &i})
    std::printf("2.5d task3 50 deg: %s after %d, max dist %.4f m, max radius %.1f px\n",
                outcome_name(r->outcome), r->iterations, r->max_camera_distance_m,
                r->max_feature_radius_px);
  EXPECT_EQ(t.outcome, Outcome::kConverged);
  EXPECT_NE(g.max_camera_distance_m, t.max_camera_distance_m);
  EXPECT_NE(i.max_camera_distance_m, t.max_camera_distance_m);
  EXPECT_NE(i.max_camera_distance_m, g.max_camera_distance_m);
}

TEST(DepthEstimateLaw, TwoHalfDDepthIgnoresTheUnobservableNormalOfAPureRotation) {
  // Task 1 at 120 deg, camera held still, 0.8 px of noise: t/d is at noise level, so the
  // normal of the decomposition is unobservable and the tracker's choice (closest to the
  // previous iteration's) wanders, at times almost into the image plane. Eq. (11)'s d^* rho
  // must stay the reference point's depth, here exactly 1.4 m: rho of eq. (9) is a ratio of
  // two projections on the same normal, and Z* = d^* / (n*^T m*) takes the goal's known normal.
  // v is linear in the depth and nothing else in the command depends on it, so against the
  // goal mode (constant Z* = 1.4 m, the exact depth of a pure rotation), fed the same frames,
  // the true mode's v is the goal mode's times Z^ / 1.4 = rho, which the noise keeps within a
  // few per cent of 1 (largest deviation over these 3000 frames: 5.2 %; with the
  // decomposition's normal in Z* = d^* / (n^T m*) it reaches 20 times the depth).
  const Pose T = task_pose(TaskKind::kOpticalAxisRotation, 120);
  ControllerOptions opt;
  opt.gains = Gains::Constant(kGain);
  const std::unique_ptr<Controller> ct = make_controller("2.5d", opt), cg = make_controller("2.5d", opt);
  ASSERT_NE(ct, nullptr);
  ASSERT_NE(cg, nullptr);
  const Goal g = goal_of();
  const Points3 P = points_in_camera(Target().points_goal(), T);
  Features truth;
  for (int i = 0; i < kNumPoints; ++i) truth.col(i) = Intrinsics().project(P.col(i));
  ct->reset(g);
  cg->reset(g);
  PixelNoise noise(0.8, 2003);
  int not_ok = 0;
  double worst = 0;
  for (int k = 0; k < 3000; ++k) {
    Observation obs;
    obs.px = truth;
    noise.apply(obs.px);
    obs.z_hat_m = depths_at(T);
    obs.d_hat_m = g.distance_m;
    obs.iteration = k;
    Observation og = obs;
    og.depth = DepthMode::kGoal;
    og.z_hat_m = g.z_m;
    Twist tt, tg;
    const CommandStatus st = ct->command(obs, g, &tt);
    ASSERT_EQ(cg->command(og, g, &tg), CommandStatus::kOk) << "frame " << k;
    if (st != CommandStatus::kOk) {
      ++not_ok;
      continue;
    }
    EXPECT_NEAR((tt.w - tg.w).norm(), 0.0, 1e-12);
    const double scale = tt.v.dot(tg.v) / tg.v.squaredNorm();  // Z^ / 1.4
    EXPECT_NEAR((tt.v - scale * tg.v).norm(), 0.0, 1e-9 * tg.v.norm()) << "frame " << k;
    worst = std::max(worst, std::abs(scale - 1));
  }
  std::printf("2.5d held at 120 deg, 0.8 px: %d of 3000 commands numerical, largest |Z^/1.4 - 1| %.3g\n",
              not_ok, worst);
  EXPECT_EQ(not_ok, 0);
  EXPECT_LT(worst, 0.1);
}

}  // namespace
}  // namespace vs
