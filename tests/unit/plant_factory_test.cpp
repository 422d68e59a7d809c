// The work cell from a spec: plant keys read and checked (messages with line:column), the
// section 3.5 defaults, the factory's plant / sensor / believed intrinsics, and a sweep on the
// arm that records joint angles.
#include <gtest/gtest.h>

#include <string>

#include "camera/rendered_camera.h"
#include "plant/kinematic_plant.h"
#include "plant/puma560_model.h"
#include "plant/puma560_plant.h"
#include "spec/spec_yaml.h"
#include "spec_parse_helpers.h"
#include "sweep/plant_factory.h"
#include "sweep/sweep.h"

namespace vs {
namespace {

using spec::test::all_errors;
using spec::test::parse_ok;
using spec::test::one_error;

constexpr double kDeg = M_PI / 180.0;

const char* kArmSpec = R"(name: arm
task: {kind: optical_axis_rotation, magnitudes: 30}
controllers: [ibvs, hvs]
plant: {kind: puma560}
)";

std::string arm_with(const std::string& plant_body, const std::string& extra = "") {
  return "name: arm\ntask: {kind: optical_axis_rotation, magnitudes: 30}\ncontrollers: ibvs\n" +
         extra + "plant:\n  kind: puma560\n" + plant_body;
}

// ------------------------------------------------------------------------------------------
// Defaults

TEST(PlantSpec, Puma560DefaultsAreSection35) {
  const spec::Spec s = parse_ok(kArmSpec);
  const Intrinsics K = spec::intrinsics_of(s.camera);
  EXPECT_DOUBLE_EQ(K.focal_px, 1200.0);  // docs/ARM.md: the "1.2 mm" lens read as 12 mm
  EXPECT_DOUBLE_EQ(K.u0_px, 319.5);      // centred: OpenCV pixel centres
  EXPECT_DOUBLE_EQ(K.v0_px, 239.5);
  EXPECT_EQ(K.width_px, 640);
  EXPECT_EQ(K.height_px, 480);
  EXPECT_DOUBLE_EQ(s.target.half_size_m, 0.0254);  // 5.08 cm square
  EXPECT_DOUBLE_EQ(s.target.depth_m, 0.60);         // goal 60 cm above the plane
  // A kinematic spec keeps the simulation defaults (section 3.4).
  const spec::Spec k = parse_ok("name: k\ntask: {magnitudes: 30}\ncontrollers: ibvs\n");
  EXPECT_DOUBLE_EQ(spec::intrinsics_of(k.camera).focal_px, 780.0);
  EXPECT_EQ(spec::intrinsics_of(k.camera).width_px, 0);
  EXPECT_DOUBLE_EQ(k.target.depth_m, 1.4);
}

// The spec takes the arm's defaults from Puma560Config and converts them the plant's way, so
// a spec that leaves the keys out builds exactly the plant's default config.
TEST(PlantSpec, SpecDefaultsAreThePlantsDefaults) {
  const spec::Spec s = parse_ok(kArmSpec);
  const Puma560Config c = puma560_config_of(s), d;
  EXPECT_TRUE(c.q_goal_rad == d.q_goal_rad) << c.q_goal_rad.transpose();
  EXPECT_TRUE(c.T_flange_cam.R == d.T_flange_cam.R) << c.T_flange_cam.R;
  EXPECT_TRUE(c.T_flange_cam.t == d.T_flange_cam.t) << c.T_flange_cam.t.transpose();
  EXPECT_TRUE(c.T_flange_cam_believed.R == d.T_flange_cam.R) << c.T_flange_cam_believed.R;
  EXPECT_EQ(c.torque_limit_nm, d.torque_limit_nm);
  EXPECT_EQ(c.rate_limit_rad_s, d.rate_limit_rad_s);
  EXPECT_DOUBLE_EQ(c.frame_period_s, d.frame_period_s);
  EXPECT_DOUBLE_EQ(c.physics_dt_s, d.physics_dt_s);
  EXPECT_DOUBLE_EQ(c.joint_limit_margin_rad, d.joint_limit_margin_rad);
  EXPECT_EQ(c.gravity, d.gravity);
  EXPECT_EQ(c.friction, d.friction);
  EXPECT_EQ(c.motor_inertia, d.motor_inertia);
  const RenderConfig r = render_config_of(s), rd;
  EXPECT_DOUBLE_EQ(r.dot_radius_m, rd.dot_radius_m);
  EXPECT_DOUBLE_EQ(r.noise_sigma_grey, rd.noise_sigma_grey);
  // No calibration error by default: the controller believes the truth.
  const Intrinsics B = believed_intrinsics_of(s), K = spec::intrinsics_of(s.camera);
  EXPECT_EQ(B.focal_px, K.focal_px);
  EXPECT_EQ(B.u0_px, K.u0_px);
  EXPECT_EQ(B.v0_px, K.v0_px);
}

// ------------------------------------------------------------------------------------------
// Every key reaches the plant, the camera and the controllers

const char* kFullArm = R"(name: arm_full
camera: {focal_length_m: 0.01, image_size_px: [800, 600], principal_point_px: [400, 300]}
target: {half_size_m: 0.03, depth_m: 0.5}
task: {kind: optical_axis_rotation, magnitudes: 30}
controllers: [ibvs, kd]
plant:
  kind: puma560
  frame_period_s: 0.04
  physics_dt_s: 0.002
  torque_limit_nm: [90, 180, 80, 20, 15, 16]
  rate_limit_rad_s: [2, 2, 2, 4, 4, 4]
  gravity: false
  motor_inertia: false
  friction: false
  joint_limit_margin_rad: 0.02
  goal_joints_deg: [10, 40, -175, 5, -40, 120]
  hand_eye: {translation_m: [0.01, 0.04, 0.06], theta_u_deg: [0, 0, 90]}
  calibration_error:
    hand_eye: {translation_m: [0.002, -0.003, 0.004], theta_u_deg: [1, -2, 3]}
    focal_scale: 1.05
    principal_point_px: [3, -2]
  dot_radius_m: 0.005
  sensor_noise_grey: 2.5
)";

TEST(PlantFactory, EveryKeyReachesThePlantAndTheCamera) {
  const spec::Spec s = parse_ok(kFullArm);
  const Puma560Config c = puma560_config_of(s);
  EXPECT_DOUBLE_EQ(c.frame_period_s, 0.04);
  EXPECT_DOUBLE_EQ(c.physics_dt_s, 0.002);
  EXPECT_EQ(c.torque_limit_nm, (std::array<double, 6>{90, 180, 80, 20, 15, 16}));
  EXPECT_EQ(c.rate_limit_rad_s, (std::array<double, 6>{2, 2, 2, 4, 4, 4}));
  EXPECT_FALSE(c.gravity);
  EXPECT_FALSE(c.motor_inertia);
  EXPECT_FALSE(c.friction);
  EXPECT_DOUBLE_EQ(c.joint_limit_margin_rad, 0.02);
  const double q[6] = {10, 40, -175, 5, -40, 120};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(c.q_goal_rad[i], q[i] * kDeg, 1e-15);
  // True hand-eye: 90 deg about z, so the camera's x axis is the flange's y axis.
  EXPECT_LT((c.T_flange_cam.R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((c.T_flange_cam.t - Eigen::Vector3d(0.01, 0.04, 0.06)).norm(), 1e-15);
  // Believed = true * E: the believed camera origin is E.t in the true camera frame, and the
  // rotation from the true to the believed camera frame is E.R (theta u = (1, -2, 3) deg).
  const Pose E = c.T_flange_cam.inverse() * c.T_flange_cam_believed;
  EXPECT_LT((E.t - Eigen::Vector3d(0.002, -0.003, 0.004)).norm(), 1e-15);
  EXPECT_LT((theta_u(E.R) - Eigen::Vector3d(1, -2, 3) * kDeg).norm(), 1e-12);
  const RenderConfig r = render_config_of(s);
  EXPECT_DOUBLE_EQ(r.dot_radius_m, 0.005);
  EXPECT_DOUBLE_EQ(r.noise_sigma_grey, 2.5);
  // The true camera is the camera section; the believed one is off by the calibration error.
  const Intrinsics K = spec::intrinsics_of(s.camera), B = believed_intrinsics_of(s);
  EXPECT_DOUBLE_EQ(K.focal_px, 1000.0);
  EXPECT_DOUBLE_EQ(K.u0_px, 400.0);
  EXPECT_DOUBLE_EQ(B.focal_px, 1050.0);
  EXPECT_DOUBLE_EQ(B.u0_px, 403.0);
  EXPECT_DOUBLE_EQ(B.v0_px, 298.0);
  EXPECT_EQ(B.width_px, 800);
  EXPECT_DOUBLE_EQ(s.target.half_size_m, 0.03);  // given: not replaced by the 3.5 defaults
}

TEST(PlantFactory, MakePlanBuildsTheArmTheRenderedCameraAndBelievedIntrinsics) {
  const spec::Spec s = parse_ok(kFullArm);
  const SweepPlan plan = make_plan(s);
  auto plant = plan.setup.make_plant();
  auto* arm = dynamic_cast<Puma560Plant*>(plant.get());
  ASSERT_NE(arm, nullptr);
  EXPECT_EQ(arm->num_joints(), 6);
  EXPECT_EQ(arm->physics_steps_per_frame(), 20);  // 0.04 s / 0.002 s
  EXPECT_LT((arm->config().q_goal_rad - puma560_config_of(s).q_goal_rad).norm(), 1e-15);
  // The goal camera frame is the plant's world: at the goal configuration the camera is there.
  ASSERT_EQ(arm->reset(Pose::Identity()), StepStatus::kOk);
  EXPECT_LT(arm->camera().t.norm(), 1e-9);
  auto sensor = plan.setup.make_sensor(0.0);
  auto* cam = dynamic_cast<RenderedCamera*>(sensor.get());
  ASSERT_NE(cam, nullptr);
  EXPECT_DOUBLE_EQ(cam->intrinsics().focal_px, 1000.0);  // the truth
  EXPECT_DOUBLE_EQ(cam->config().dot_radius_m, 0.005);
  EXPECT_DOUBLE_EQ(cam->config().noise_sigma_grey, 2.5);
  for (const char* c : {"ibvs", "kd"}) {
    const Intrinsics& B = plan.setup.controllers.at(c).options.intrinsics;
    EXPECT_DOUBLE_EQ(B.focal_px, 1050.0) << c;
    EXPECT_DOUBLE_EQ(B.u0_px, 403.0) << c;
    EXPECT_DOUBLE_EQ(B.v0_px, 298.0) << c;
  }
  // Each call builds a new plant (one per worker thread).
  auto other = plan.setup.make_plant();
  EXPECT_NE(other.get(), plant.get());

  // The kinematic plant keeps the paper's simulation pieces and the true intrinsics.
  const spec::Spec k = parse_ok("name: k\ntask: {magnitudes: 30}\ncontrollers: ibvs\n");
  const SweepPlan kp = make_plan(k);
  EXPECT_NE(dynamic_cast<KinematicPlant*>(kp.setup.make_plant().get()), nullptr);
  EXPECT_NE(dynamic_cast<IdealCamera*>(kp.setup.make_sensor(0.0).get()), nullptr);
  EXPECT_DOUBLE_EQ(kp.setup.controllers.at("ibvs").options.intrinsics.focal_px, 780.0);
}

TEST(PlantFactory, SweepOnTheArmRecordsJointAnglesAndMatchesAcrossThreads) {
  // IBVS, 30 deg about the optical axis, with explicit gains (no tuning in a unit test).
  const spec::Spec s = parse_ok(std::string(kArmSpec) +
                                "gains: {auto: false, ibvs: 0.15, hvs: 0.15}\n"
                                "halt: {converged_on: max, steady_px: 0.5, steady_window: 10,"
                                " max_iterations: 500}\nrecord: [{controller: ibvs}]\n"
                                "telemetry: {enabled: false}\n");
  const SweepPlan plan = make_plan(s);
  ASSERT_EQ(plan.episodes.size(), 2u);
  SweepRunOptions one, two;
  two.threads = 2;
  const SweepOutput a = run_sweep(plan, one), b = run_sweep(plan, two);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(is_success(a.results[i].outcome)) << plan.episodes[i].controller << ": "
                                                  << outcome_name(a.results[i].outcome);
    EXPECT_EQ(a.results[i].iterations, b.results[i].iterations);
    EXPECT_EQ(a.results[i].final_error_px, b.results[i].final_error_px);
  }
  ASSERT_EQ(a.trajectories.count(0), 1u);
  const Trajectory& t = a.trajectories.at(0);
  ASSERT_GE(t.size(), 2u);
  EXPECT_EQ(t.front().num_joints, 6);
  // The first row is the IK solution of the initial pose: the camera 30 deg about its axis
  // from the goal, i.e. FK of the recorded joints with the true hand-eye gives that pose.
  const Puma560Config c = puma560_config_of(s);
  const Pose T_base_goal = puma560::forward_kinematics(c.q_goal_rad) * c.T_flange_cam;
  const Pose T0 = T_base_goal.inverse() * puma560::forward_kinematics(t.front().joints_rad) *
                  c.T_flange_cam;
  EXPECT_LT((T0.t - t.front().position_m).norm(), 1e-9);
  EXPECT_NEAR(theta_u(T0.R).z(), 30.0 * kDeg, 1e-9);
  // At the end the arm is back near the goal configuration (the last row is the halt).
  EXPECT_LT((t.back().joints_rad - c.q_goal_rad).cwiseAbs().maxCoeff(), 0.5 * kDeg);
}

// ------------------------------------------------------------------------------------------
// Errors: message, key path and position

TEST(PlantSpec, ArmKeysNeedKindPuma560) {
  EXPECT_EQ(one_error("name: k\ntask: {magnitudes: 30}\ncontrollers: ibvs\n"
                      "plant: {kind: kinematic, frame_period_s: 0.02}\n"),
            "t.yaml:4:42: plant.frame_period_s: plant.frame_period_s is only used with kind: "
            "puma560 (expected plant.kind: puma560, or no plant.frame_period_s)");
  // The kinematic plant does not read the arm's keys: a value the arm would refuse is still
  // a key of the other kind, and every such key is named, nested ones too.
  const spec::ParseResult r = spec::parse_spec_string(
      "name: k\ntask: {magnitudes: 30}\ncontrollers: ibvs\n"
      "plant: {physics_dt_s: -1, dot_radius_m: 0.01,\n"
      "        calibration_error: {focal_scale: 1.1, hand_eye: {translation_m: [0, 0, 0.01]}}}\n",
      "t.yaml");
  ASSERT_EQ(r.errors.size(), 3u);
  EXPECT_EQ(r.errors[0].str(),
            "t.yaml:4:23: plant.physics_dt_s: plant.physics_dt_s is only used with kind: "
            "puma560 (expected plant.kind: puma560, or no plant.physics_dt_s)");
  EXPECT_EQ(r.errors[1].str(),
            "t.yaml:4:41: plant.dot_radius_m: plant.dot_radius_m is only used with kind: "
            "puma560 (expected plant.kind: puma560, or no plant.dot_radius_m)");
  EXPECT_EQ(r.errors[2].str(),
            "t.yaml:5:57: plant.calibration_error.hand_eye: plant.calibration_error.hand_eye "
            "is only used with kind: puma560 (expected plant.kind: puma560, or no "
            "plant.calibration_error.hand_eye)");
  // A key neither kind has is unknown, with the kinematic plant's keys as the alternatives.
  EXPECT_EQ(one_error("name: k\ntask: {magnitudes: 30}\ncontrollers: ibvs\n"
                      "plant: {kind: kinematic, inertia: true}\n"),
            "t.yaml:4:26: plant.inertia: unknown key 'inertia' (expected one of: kind, "
            "calibration_error)");
  // The kind is read first, wherever it is written in the map.
  EXPECT_TRUE(spec::parse_spec_string("name: a\ntask: {magnitudes: 30}\ncontrollers: ibvs\n"
                                      "plant: {gravity: false, kind: puma560}\n", "t.yaml")
                  .spec->servo().plant.is_puma560());
}

TEST(PlantSpec, UnknownAndMistypedKeys) {
  EXPECT_EQ(one_error(arm_with("  torque_limits_nm: [1, 2, 3, 4, 5, 6]\n")),
            "t.yaml:6:3: plant.torque_limits_nm: unknown key 'torque_limits_nm', did you mean "
            "'torque_limit_nm'? (expected one of: kind, frame_period_s, physics_dt_s, "
            "torque_limit_nm, rate_limit_rad_s, gravity, motor_inertia, friction, "
            "joint_limit_margin_rad, goal_joints_deg, hand_eye, calibration_error, "
            "dot_radius_m, sensor_noise_grey)");
  EXPECT_EQ(one_error(arm_with("  torque_limit_nm: [1, 2, 3]\n")),
            "t.yaml:6:20: plant.torque_limit_nm: wrong length: got 3 values (expected a list "
            "of 6 numbers > 0)");
  EXPECT_EQ(one_error(arm_with("  rate_limit_rad_s: [1, 2, 3, 4, 0, 6]\n")),
            "t.yaml:6:34: plant.rate_limit_rad_s[4]: 0 is out of range (expected a number > 0)");
  EXPECT_EQ(one_error(arm_with("  calibration_error: {focal_scale: 0}\n")),
            "t.yaml:6:36: plant.calibration_error.focal_scale: 0 is out of range (expected a "
            "number in 0.001..1000)");
  EXPECT_EQ(one_error(arm_with("  calibration_error: {hand_eye: {theta_deg: [0, 0, 1]}}\n")),
            "t.yaml:6:34: plant.calibration_error.hand_eye.theta_deg: unknown key 'theta_deg', "
            "did you mean 'theta_u_deg'? (expected one of: translation_m, theta_u_deg)");
  EXPECT_EQ(one_error(arm_with("  gravity: 1.5\n")),
            "t.yaml:6:12: plant.gravity: wrong type: got '1.5' (expected true or false)");
  EXPECT_EQ(one_error(arm_with("  sensor_noise_grey: 300\n")),
            "t.yaml:6:22: plant.sensor_noise_grey: 300 is out of range (expected a number in "
            "0..255)");
  EXPECT_EQ(one_error("name: a\ntask: {magnitudes: 30}\ncontrollers: ibvs\nplant: puma56\n"),
            "t.yaml:4:8: plant: unknown plant 'puma56', did you mean 'puma560'? (expected one "
            "of: kinematic, puma560)");
}

TEST(PlantSpec, ImpossibleCombinationsAreRefused) {
  // The arm renders a real image: no infinite image plane.
  EXPECT_EQ(one_error(arm_with("", "camera: {image_size_px: [0, 0]}\n")),
            "t.yaml:4:25: camera.image_size_px: the puma560 work cell renders a real image: an "
            "infinite image plane ([0, 0]) is not possible (expected [width, height] > 0, e.g. "
            "[640, 480])");
  EXPECT_EQ(one_error(arm_with("", "camera: {principal_point_px: [700, 200]}\n")),
            "t.yaml:4:30: camera.principal_point_px: the principal point (700, 200) is outside "
            "the image (expected u in 0..639, v in 0..479 (OpenCV pixel centres))");
  // f = 0.05 m / 1e-5 = 5000 px: the corners at 0.0254 m and the 4 mm dot rims reach
  // 5000 * 0.0294 / 0.6 + 1 = 246 px from the centre, past the 239.5 px to the top edge. The
  // error is placed at the camera map (image_size_px is not written).
  EXPECT_EQ(one_error(arm_with("", "camera: {focal_length_m: 0.05}\n")),
            "t.yaml:4:9: camera.image_size_px: at the goal the dots reach 246 px from the "
            "principal point: they do not fit in the image (expected a larger image, a shorter "
            "focal length, or a smaller target)");
  EXPECT_EQ(one_error(arm_with("  physics_dt_s: 0.05\n")),
            "t.yaml:6:17: plant.physics_dt_s: the physics step 0.05 s is longer than a frame "
            "(0.03333333333333333 s) (expected physics_dt_s <= frame_period_s)");
  EXPECT_EQ(one_error(arm_with("  goal_joints_deg: [0, 45, -180, 0, -100, 140]\n")),
            "t.yaml:6:37: plant.goal_joints_deg[4]: joint 5 at -100 deg is not inside its "
            "limits (expected -100 < q5 < 100 deg, clear of joint_limit_margin_rad)");
  EXPECT_EQ(one_error(arm_with("  dot_radius_m: 0.03\n")),
            "t.yaml:6:17: plant.dot_radius_m: dots of radius 0.03 m on corners 0.0508 m apart "
            "overlap (expected plant.dot_radius_m < target.half_size_m)");
  EXPECT_EQ(one_error(arm_with("", "noise: {sigma_px: [0, 0.5]}\n")),
            "t.yaml:4:19: noise.sigma_px: pixel noise sigma_px 0.5 is not used on the puma560 "
            "work cell (expected noise.sigma_px: 0, and plant.sensor_noise_grey for image "
            "noise)");
  EXPECT_EQ(one_error("name: arm\ntask: {kind: optical_axis_rotation, magnitudes: 30}\n"
                      "study: homography\nplant:\n  kind: puma560\n"),
            "t.yaml:5:3: plant: plant is only used with study: servo (expected study: servo, "
            "or no plant)");
  // Through --set, positioned in the argument.
  EXPECT_EQ(one_error(kArmSpec, {"plant.goal_joints_deg=[0, 45, -180, 0, -45, 270]"}),
            "--set:1:45: plant.goal_joints_deg[5]: joint 6 at 270 deg is not inside its limits "
            "(expected -266 < q6 < 266 deg, clear of joint_limit_margin_rad)");
}

TEST(PlantSpec, ResolvedSpecReadsBackEqual) {
  const spec::Spec s = parse_ok(kFullArm);
  const std::string yaml = spec::to_yaml_string(s);
  const spec::Spec t = parse_ok(yaml);
  EXPECT_EQ(spec::to_yaml_string(t), yaml);
  EXPECT_NE(yaml.find("sensor_noise_grey: 2.5"), std::string::npos) << yaml;
  // The 3.5 defaults are written out explicitly in the resolved spec of a work-cell spec.
  const std::string arm = spec::to_yaml_string(parse_ok(kArmSpec));
  EXPECT_NE(arm.find("image_size_px: [640, 480]"), std::string::npos) << arm;
  EXPECT_EQ(spec::to_yaml_string(parse_ok(arm)), arm);
  // The kinematic plant's resolved spec has no arm keys.
  const std::string k =
      spec::to_yaml_string(parse_ok("name: k\ntask: {magnitudes: 30}\ncontrollers: ibvs\n"));
  EXPECT_EQ(k.find("frame_period_s"), std::string::npos) << k;
}

}  // namespace
}  // namespace vs
