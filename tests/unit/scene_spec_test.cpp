// The scene keys of a spec beyond the paper's square: camera.distortion and camera.undistort,
// noise kinds, the believed intrinsics on the kinematic plant. Each read, reaching the sensor
// and controllers, round-tripping, and refused with file:line:column when wrong.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "camera/rendered_camera.h"
#include "spec/spec_yaml.h"
#include "spec_parse_helpers.h"
#include "sweep/plant_factory.h"
#include "sweep/sweep.h"

namespace vs {
namespace {

using spec::test::all_errors;
using spec::test::parse_ok;
using spec::test::one_error;

const std::string kHead = "name: s\ntask: {magnitudes: 30}\ncontrollers: ibvs\n";
// The same three lines for the homography study, which runs no controllers.
const std::string kStudyHead = "name: s\ntask: {magnitudes: 30}\ndescription: d\n";

TEST(CameraSpec, DistortionAndUndistortReachTheSensor) {
  const spec::Spec s = parse_ok(kHead +
                                "camera:\n"
                                "  image_size_px: [640, 480]\n"
                                "  principal_point_px: [319.5, 239.5]\n"
                                "  distortion: {k1: -0.2, k2: 0.05, p1: 0.001, p2: -0.002, k3: 0.01}\n"
                                "  undistort: false\n");
  EXPECT_EQ(s.camera.distortion.k1, -0.2);
  EXPECT_EQ(s.camera.distortion.k3, 0.01);
  EXPECT_FALSE(s.camera.undistort);
  const SweepPlan plan = make_plan(s);
  const auto sensor = plan.setup.make_sensor(0.0);
  EXPECT_TRUE(sensor->lens().distorted());
  EXPECT_FALSE(sensor->lens().undistorts());
  EXPECT_EQ(sensor->lens().distortion().p2, -0.002);
  // Round trip through the resolved spec.
  const spec::Spec back = parse_ok(spec::to_yaml_string(s));
  EXPECT_EQ(back.camera.distortion.p1, 0.001);
  EXPECT_FALSE(back.camera.undistort);
}

TEST(CameraSpec, DefaultsAreThePapersCamera) {
  const spec::Spec s = parse_ok(kHead);
  EXPECT_EQ(s.camera.distortion.k1, 0.0);
  EXPECT_TRUE(s.camera.undistort);
  EXPECT_EQ(s.noise.kind, "gaussian");
  const SweepPlan plan = make_plan(s);
  const auto sensor = plan.setup.make_sensor(0.3);
  EXPECT_FALSE(sensor->lens().distorted());
  EXPECT_FALSE(sensor->intrinsics().finite());
  EXPECT_DOUBLE_EQ(plan.setup.controllers.at("ibvs").options.intrinsics.focal_px, 780.0);
}

TEST(CameraSpec, CalibrationErrorOfTheBelievedIntrinsicsOnTheKinematicPlant) {
  const spec::Spec s = parse_ok(kHead +
                                "plant:\n  calibration_error: {focal_scale: 1.05, "
                                "principal_point_px: [4, -3]}\n");
  const SweepPlan plan = make_plan(s);
  const Intrinsics& believed = plan.setup.controllers.at("ibvs").options.intrinsics;
  EXPECT_DOUBLE_EQ(believed.focal_px, 780.0 * 1.05);
  EXPECT_EQ(believed.u0_px, 4.0);
  EXPECT_EQ(believed.v0_px, -3.0);
  EXPECT_DOUBLE_EQ(plan.setup.make_sensor(0.0)->intrinsics().focal_px, 780.0);  // the truth
  const spec::Spec back = parse_ok(spec::to_yaml_string(s));
  EXPECT_EQ(back.servo().plant.calibration_error.focal_scale, 1.05);
  // The hand-eye error is the work cell's.
  EXPECT_EQ(one_error(kHead + "plant:\n  calibration_error: {hand_eye: {translation_m: [0, 0, 0.01]}}\n"),
            "t.yaml:5:33: plant.calibration_error.hand_eye: plant.calibration_error.hand_eye is "
            "only used with kind: puma560 (expected plant.kind: puma560, or no "
            "plant.calibration_error.hand_eye)");
}

TEST(CameraSpec, TheArmRendersThroughTheLens) {
  const spec::Spec s = parse_ok(kHead + "camera: {distortion: {k1: -0.1}}\nplant: {kind: puma560}\n");
  const auto sensor = make_plan(s).setup.make_sensor(0.0);
  ASSERT_NE(dynamic_cast<RenderedCamera*>(sensor.get()), nullptr);
  EXPECT_EQ(sensor->lens().distortion().k1, -0.1);
}

TEST(CameraSpec, BadDistortionIsRefusedWithItsPosition) {
  EXPECT_EQ(one_error(kHead + "camera:\n  distortion: {k1: -0.2}\n"),
            "t.yaml:5:15: camera.distortion: a distorted lens needs a finite image (expected "
            "camera.image_size_px: [width, height] > 0)");
  // k1 = -2 folds at r = 0.408 (distorted radius 0.272); the corner of a 640x480 image at
  // f = 780 is at 0.513.
  EXPECT_EQ(one_error(kHead + "camera:\n  image_size_px: [640, 480]\n"
                              "  principal_point_px: [319.5, 239.5]\n  distortion: {k1: -2}\n"),
            "t.yaml:7:15: camera.distortion: the radial distortion folds over at normalized "
            "radius 0.4083, inside the image (its corner is at 0.5128) (expected coefficients "
            "whose radial map increases out to the image's corners)");
  EXPECT_EQ(one_error(kHead + "camera:\n  image_size_px: [640, 480]\n  principal_point_px: [319.5, 239.5]\n  distortion: {k1: -0.2, p3: 0}\n"),
            "t.yaml:7:26: camera.distortion.p3: unknown key 'p3', did you mean 'p1'? (expected "
            "one of: k1, k2, p1, p2, k3)");
  EXPECT_EQ(one_error(kHead + "camera: {image_size_px: [640, 480], distortion: {p1: 2}}\n"),
            "t.yaml:4:54: camera.distortion.p1: 2 is out of range (expected a number in -1..1)");
  EXPECT_EQ(one_error(kHead + "camera: {undistort: maybe}\n"),
            "t.yaml:4:21: camera.undistort: wrong type: got 'maybe' (expected true or false)");
}

TEST(NoiseSpec, KindsAndTheirKeys) {
  const spec::Spec q = parse_ok(kHead + "noise: {kind: uniform_quantization, quantization_px: 0.5}\n");
  EXPECT_EQ(noise_model_of(q, 0.2).kind, NoiseKind::kUniformQuantization);
  EXPECT_EQ(noise_model_of(q, 0.2).quantization_px, 0.5);
  EXPECT_EQ(noise_model_of(q, 0.2).sigma_px, 0.2);
  const spec::Spec o = parse_ok(kHead + "noise: {kind: gaussian_with_outliers, outlier_probability: "
                                        "0.05, outlier_px: 15}\n");
  EXPECT_EQ(noise_model_of(o, 0).kind, NoiseKind::kGaussianWithOutliers);
  EXPECT_EQ(noise_model_of(o, 0).outlier_probability, 0.05);
  EXPECT_EQ(noise_model_of(o, 0).outlier_px, 15.0);
  EXPECT_EQ(parse_ok(spec::to_yaml_string(o)).noise.outlier_px, 15.0);
  EXPECT_EQ(parse_ok(spec::to_yaml_string(q)).noise.quantization_px, 0.5);
  // Outliers are random at sigma_px 0 too: those cells' trials are not one episode.
  EXPECT_FALSE(make_plan(o).setup.noise_free_trials_identical);
  EXPECT_TRUE(make_plan(q).setup.noise_free_trials_identical);

  EXPECT_EQ(one_error(kHead + "noise: {kind: salt}\n"),
            "t.yaml:4:15: noise.kind: unknown value 'salt' (expected one of: gaussian, "
            "uniform_quantization, gaussian_with_outliers)");
  EXPECT_EQ(one_error(kHead + "noise: {outlier_px: 3}\n"),
            "t.yaml:4:21: noise.outlier_px: noise.outlier_px is only used with kind: "
            "gaussian_with_outliers (expected noise.kind: gaussian_with_outliers, or no "
            "noise.outlier_px)");
  EXPECT_EQ(one_error(kHead + "noise: {kind: gaussian_with_outliers, outlier_probability: 1.5}\n"),
            "t.yaml:4:60: noise.outlier_probability: 1.5 is out of range (expected a number in "
            "0..1)");
  EXPECT_EQ(one_error(kHead + "noise: {kind: uniform_quantization, quantization_px: 0}\n"),
            "t.yaml:4:54: noise.quantization_px: 0 is out of range (expected a number in "
            "1e-06..1000)");
  EXPECT_EQ(one_error(kHead + "noise: {kind: uniform_quantization}\nplant: {kind: puma560}\n"),
            "t.yaml:4:15: noise.kind: noise kind uniform_quantization is not used on the "
            "puma560 work cell (expected noise.kind: gaussian, and plant.sensor_noise_grey for "
            "image noise)");
  EXPECT_EQ(one_error(kStudyHead + "study: homography\nnoise: {kind: uniform_quantization}\n"),
            "t.yaml:5:15: noise.kind: the homography study adds Gaussian noise: noise kind "
            "uniform_quantization is only used with study: servo (expected noise.kind: gaussian, "
            "or study: servo)");
  EXPECT_EQ(one_error(kStudyHead + "study: homography\ncamera: {image_size_px: [640, 480], "
                              "principal_point_px: [319.5, 239.5], distortion: {k1: 0.1}}\n"),
            "t.yaml:5:85: camera.distortion: the homography study measures the pinhole "
            "projection: camera.distortion is only used with study: servo (expected study: "
            "servo, or no camera.distortion)");
}

// ------------------------------------------------------------------------------------------
// Initial poses: explicit lists and random draws

const std::string kRandom =
    "name: r\nseed: 11\ncontrollers: [ibvs]\n"
    "camera: {image_size_px: [640, 480], principal_point_px: [319.5, 239.5]}\n"
    "task:\n  kind: random_pose\n  count: 40\n  distribution:\n"
    "    translation_m: {kind: uniform, min: 0.1, max: 0.4}\n"
    "    rotation_deg: {kind: uniform, min: 5, max: 40}\n";

TEST(RandomPoses, DrawnFromTheStatedDistributionsAndAllInView) {
  const spec::Spec s = parse_ok(kRandom);
  EXPECT_EQ(s.task.magnitudes.values.size(), 40u);
  EXPECT_EQ(s.task.magnitudes.values.back(), 39.0);
  const RandomPoses drawn = spec::random_poses_of(s);
  ASSERT_TRUE(drawn.complete);
  ASSERT_EQ(drawn.poses.size(), 40u);
  const Lens lens = spec::lens_of(s.camera);
  const Points3 P = target_of(s).points_goal();
  int redraws = 0;
  for (size_t i = 0; i < drawn.poses.size(); ++i) {
    const Pose& T = drawn.poses[i];
    EXPECT_GE(T.t.norm(), 0.1 - 1e-12);
    EXPECT_LE(T.t.norm(), 0.4 + 1e-12);
    EXPECT_GE(rotation_angle(T.R) * 180 / M_PI, 5 - 1e-9);
    EXPECT_LE(rotation_angle(T.R) * 180 / M_PI, 40 + 1e-9);
    EXPECT_TRUE(target_in_view(lens, P, T));
    redraws += drawn.redraws[i];
  }
  // A 640x480 image at f = 780 px sees +-0.57 m at 1.4 m: displacements of up to 0.4 m and
  // 40 deg put the square off the image often enough that some draws are refused.
  EXPECT_GT(redraws, 0);
  // The plan's episodes start at the drawn poses, pose i at magnitude i.
  const SweepPlan plan = make_plan(s);
  ASSERT_EQ(plan.episodes.size(), 40u);
  for (const Episode& ep : plan.episodes) {
    const Pose& T = drawn.poses[static_cast<size_t>(ep.magnitude)];
    EXPECT_EQ(ep.T_goal_cam_initial.t, T.t);
    EXPECT_EQ(ep.T_goal_cam_initial.R, T.R);
  }
}

TEST(RandomPoses, UniformDirectionAndAngleOverManyDraws) {
  PoseDistribution d;
  d.translation_m = {MagnitudeDistribution::Kind::kUniform, 1.0, 1.0, 0, 0};
  d.rotation_rad = {MagnitudeDistribution::Kind::kNormal, 0, 0, 0.3, 0.1};
  const int n = 20000;
  const RandomPoses r = draw_random_poses(d, n, 5, [](const Pose&) { return true; });
  Eigen::Vector3d mean_dir = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_sq = Eigen::Vector3d::Zero();
  double mean_angle = 0;
  for (const Pose& T : r.poses) {
    mean_dir += T.t / n;
    mean_sq += T.t.cwiseAbs2() / n;
    mean_angle += rotation_angle(T.R) / n;
  }
  // Uniform on the sphere: each coordinate has mean 0 and variance 1/3 (standard errors
  // 0.004 and 0.002 over 20000 draws).
  EXPECT_LT(mean_dir.cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT((mean_sq.array() - 1.0 / 3).abs().maxCoeff(), 0.01);
  // N(0.3, 0.1): never negative here to 3 sigma, so the angle's mean is the mean.
  EXPECT_NEAR(mean_angle, 0.3, 0.005);
}

TEST(RandomPoses, ReproducibleBySeedAndIndependentOfThreads) {
  const spec::Spec s = parse_ok(kRandom);
  const RandomPoses a = spec::random_poses_of(s), b = spec::random_poses_of(s);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (size_t i = 0; i < a.poses.size(); ++i) EXPECT_EQ(a.poses[i].t, b.poses[i].t);
  spec::Spec other = s;
  other.seed = 12;
  EXPECT_NE(spec::random_poses_of(other).poses[0].t, a.poses[0].t);

  spec::Spec small = s;
  small.task.count = 6;
  small.task.magnitudes.values = {0, 1, 2, 3, 4, 5};
  small.servo().gains.automatic = false;
  small.servo().gains.explicit_gains["ibvs"] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  small.noise.sigma_px.values = {0.5};
  const SweepPlan plan = make_plan(small);
  SweepRunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const SweepOutput r1 = run_sweep(plan, one), r2 = run_sweep(plan, two);
  ASSERT_EQ(r1.results.size(), 6u);
  for (size_t i = 0; i < r1.results.size(); ++i) {
    EXPECT_EQ(r1.results[i].outcome, r2.results[i].outcome);
    EXPECT_EQ(r1.results[i].iterations, r2.results[i].iterations);
    EXPECT_EQ(r1.results[i].final_error_px, r2.results[i].final_error_px);
  }
  // The first six poses of 40 are the six poses of 6: a pose does not depend on the count.
  const RandomPoses six = spec::random_poses_of(small);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(six.poses[i].t, a.poses[i].t);
}

TEST(RandomPoses, PosesCsvListsEveryPoseAndItsRedraws) {
  const spec::Spec s = parse_ok(kRandom);
  const std::string csv = initial_poses_csv(s);
  const RandomPoses drawn = spec::random_poses_of(s);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "magnitude,tx_m,ty_m,tz_m,theta_ux_deg,theta_uy_deg,theta_uz_deg,redraws");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 41);
  // Row 0 reads back to the drawn pose.
  const std::string row = csv.substr(csv.find('\n') + 1);
  double v[7];
  int idx = -1, redraws = -1;
  ASSERT_EQ(std::sscanf(row.c_str(), "%d,%lf,%lf,%lf,%lf,%lf,%lf,%d", &idx, &v[0], &v[1], &v[2],
                        &v[3], &v[4], &v[5], &redraws), 8);
  EXPECT_EQ(idx, 0);
  EXPECT_EQ(v[0], drawn.poses[0].t.x());
  EXPECT_EQ(v[2], drawn.poses[0].t.z());
  EXPECT_EQ(redraws, drawn.redraws[0]);
  EXPECT_NEAR(Eigen::Vector3d(v[3], v[4], v[5]).norm(),
              rotation_angle(drawn.poses[0].R) * 180 / M_PI, 1e-9);
  EXPECT_EQ(initial_poses_csv(parse_ok(kHead)), "");
}

TEST(ExplicitPoses, EachPoseIsOneMagnitude) {
  const spec::Spec s = parse_ok(
      "name: p\ncontrollers: ibvs\ntask:\n  kind: poses\n  poses:\n"
      "    - {translation_m: [0.1, 0, 0], theta_u_deg: [0, 0, 30]}\n"
      "    - {translation_m: [0, -0.05, 0.2]}\n");
  EXPECT_EQ(s.task.magnitudes.values, (std::vector<double>{0, 1}));
  const SweepPlan plan = make_plan(s);
  ASSERT_EQ(plan.episodes.size(), 2u);
  EXPECT_EQ(plan.episodes[0].T_goal_cam_initial.t, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_NEAR(rotation_angle(plan.episodes[0].T_goal_cam_initial.R), M_PI / 6, 1e-12);
  EXPECT_EQ(plan.episodes[1].T_goal_cam_initial.t, Eigen::Vector3d(0, -0.05, 0.2));
  EXPECT_EQ(plan.episodes[1].task, "poses");
  const spec::Spec back = parse_ok(spec::to_yaml_string(s));
  ASSERT_EQ(back.task.poses.size(), 2u);
  EXPECT_EQ(back.task.poses[0].theta_u_deg[2], 30.0);
  EXPECT_EQ(back.task.magnitudes.values, s.task.magnitudes.values);
  EXPECT_EQ(parse_ok(spec::to_yaml_string(parse_ok(kRandom))).task.count, 40);
}

// A listed start the camera cannot see (on the target plane, behind it, facing away, or with
// points off a finite image) is refused at its pose or magnitude: every episode from it would end
// at iteration 0 and measure nothing.
TEST(PoseTasks, StartsTheCameraCannotSeeAreRefused) {
  const std::string unseen =
      " starts the camera where a point of the target is behind it or off the image (expected a "
      "start the camera sees (the whole target in front of it and on the image))";
  const std::string second = "t.yaml:7:7: task.poses[1]: pose 1" + unseen;
  const std::string head = "name: p\ncontrollers: ibvs\ntask:\n  kind: poses\n  poses:\n"
                           "    - {translation_m: [0.1, 0, 0.2], theta_u_deg: [0, 0, 30]}\n";
  // On the target plane, behind it, facing away.
  for (const char* bad : {"{translation_m: [0, 0, 1.4]}", "{translation_m: [0, 0, 3]}",
                          "{theta_u_deg: [0, 180, 0]}"})
    EXPECT_EQ(one_error(head + "    - " + bad + "\n"), second) << bad;
  // On a 640x480 image a sideways translation of 0.5 m puts the square off it; on the paper's
  // infinite image plane the same start is fine.
  parse_ok(head + "    - {translation_m: [0.5, 0, 0]}\n");
  EXPECT_EQ(one_error(head + "    - {translation_m: [0.5, 0, 0]}\ncamera: {image_size_px: [640, 480], "
                      "principal_point_px: [319.5, 239.5]}\n"),
            second);
  // Farther than random poses may be drawn (its projections would be lost to round-off).
  EXPECT_EQ(one_error(head + "    - {translation_m: [2000, 0, 0]}\n"),
            "t.yaml:7:7: task.poses[1]: pose 1 starts the camera 2000 m from the goal (expected "
            "at most 1000 m)");
  // kind pose: the magnitude that scales the pose behind the target.
  EXPECT_EQ(one_error("name: p\ncontrollers: ibvs\ntask: {kind: pose, pose: {translation_m: "
                      "[0, 0, 0.5]}, magnitudes: [1, 2, 3]}\n"),
            "t.yaml:3:75: task.magnitudes[2]: magnitude 3" + unseen);
}

// An error in a map that a --set created (the spec has no such section) is the --set's, not the
// file's first character; an error in the file's own map stays the file's.
TEST(Overrides, ErrorsInMapsASetCreatedNameTheSet) {
  const std::string spec = "name: p\ncontrollers: ibvs\ntask: {magnitudes: 30}\n";
  EXPECT_EQ(one_error(spec, {"task.pose.translation_m=[0,0,1]"}),
            "--set:1:1: task.pose: task.pose is only used with kind: pose (expected no task.pose "
            "for kind optical_axis_rotation)");
  EXPECT_EQ(one_error(spec, {"camera.distortion.k1=0.1"}),
            "--set:1:1: camera.distortion: a distorted lens needs a finite image (expected "
            "camera.image_size_px: [width, height] > 0)");
  EXPECT_EQ(one_error(spec + "camera: {distortion: {k1: 0.1}}\n", {"noise.trials=3"}),
            "t.yaml:4:22: camera.distortion: a distorted lens needs a finite image (expected "
            "camera.image_size_px: [width, height] > 0)");
}

TEST(PoseTasks, BadKeysAreRefusedWithTheirPositions) {
  EXPECT_EQ(one_error("name: p\ncontrollers: ibvs\ntask: {kind: poses, magnitudes: [0], poses: [{}]}\n"),
            "t.yaml:3:33: task.magnitudes: task.magnitudes is implied by kind poses (the pose "
            "index 0..N-1) (expected no task.magnitudes)");
  EXPECT_EQ(one_error("name: p\ncontrollers: ibvs\ntask: {kind: poses, poses: []}\n"),
            "t.yaml:3:28: task.poses: empty list (expected at least one pose)");
  EXPECT_EQ(one_error("name: p\ncontrollers: ibvs\ntask: {kind: random_pose, distribution: {}}\n"),
            "t.yaml:3:7: task.count: missing required key 'count' (expected an integer in "
            "1..100000)");
  EXPECT_EQ(one_error("name: p\ncontrollers: ibvs\ntask: {magnitudes: 30, count: 3}\n"),
            "t.yaml:3:31: task.count: task.count is only used with kind: random_pose (expected no "
            "task.count for kind optical_axis_rotation)");
  EXPECT_EQ(one_error("name: p\ncontrollers: ibvs\ntask:\n  kind: random_pose\n  count: 3\n"
                      "  distribution: {rotation_deg: {min: 10, max: 5}}\n"),
            "t.yaml:6:47: task.distribution.rotation_deg.max: max 5 is below min 10 (expected max "
            ">= min)");
  EXPECT_EQ(one_error("name: p\ncontrollers: ibvs\ntask:\n  kind: random_pose\n  count: 3\n"
                      "  distribution: {rotation_deg: {kind: normal, max: 5}}\n"),
            "t.yaml:6:52: task.distribution.rotation_deg.max: task.distribution.rotation_deg.max "
            "is only used with kind: uniform (expected task.distribution.rotation_deg.kind: "
            "uniform, or no task.distribution.rotation_deg.max)");
  // Turned by 170..180 deg about a random axis, the camera looks away from the target unless
  // the axis is within a degree or so of the optical axis (a 120x120 image sees +-4.4 deg):
  // about 1 draw in 7000 is in view.
  EXPECT_EQ(one_error("name: p\ncontrollers: ibvs\ncamera: {image_size_px: [120, 120], "
                      "principal_point_px: [59.5, 59.5]}\ntask:\n"
                      "  kind: random_pose\n  count: 3\n"
                      "  distribution: {rotation_deg: {min: 170, max: 180}}\n"),
            "t.yaml:7:17: task.distribution: pose 0 was redrawn 1000 times: the distribution "
            "almost never puts the whole target in front of the camera and on the image "
            "(expected a distribution of starts the camera sees (smaller translations or "
            "rotations))");
  // The ideal camera's image must hold the target at the goal.
  EXPECT_EQ(one_error(kHead + "camera: {image_size_px: [640, 480]}\n"),
            "t.yaml:4:25: camera.image_size_px: at the goal the target's points are not all on "
            "the 640x480 image (principal point (0, 0)) (expected a larger image, a principal "
            "point near its centre, a shorter focal length, or a smaller target)");
}

}  // namespace
}  // namespace vs

namespace vs {
namespace {

// The pose-list and random-pose tasks displace the DOFs their poses have: a zero gain for one
// is refused as for the scalar tasks (the camera would never move and count as steady).
TEST(PoseTasks, ZeroGainForADisplacedDofIsRefused) {
  const std::string poses = "name: p\ncontrollers: ibvs\ngains: {auto: false, ibvs: [0, 0.1, 0.1, "
                            "0.1, 0.1, 0.1]}\ntask:\n  kind: poses\n  poses:\n"
                            "    - {translation_m: [0.05, 0, 0]}\n";
  EXPECT_EQ(one_error(poses),
            "t.yaml:3:29: gains.ibvs[0]: the gain of Tx is 0, and the task needs Tx: the camera "
            "would never move, and 'steady' would count as success (expected a gain > 0 for "
            "every degree of freedom the task displaces)");
  const std::string random = "name: p\ncontrollers: ibvs\ngains: {auto: false, ibvs: [0.1, 0.1, "
                             "0.1, 0.1, 0.1, 0]}\ntask:\n  kind: random_pose\n  count: 3\n"
                             "  distribution: {rotation_deg: {min: 5, max: 10}}\n";
  EXPECT_EQ(one_error(random),
            "t.yaml:3:54: gains.ibvs[5]: the gain of wz is 0, and the task needs wz: the camera "
            "would never move, and 'steady' would count as success (expected a gain > 0 for "
            "every degree of freedom the task displaces)");
  // A pure translation draws no rotation: zero rotation gains are then allowed.
  parse_ok("name: p\ncontrollers: ibvs\ngains: {auto: false, ibvs: [0.1, 0.1, 0.1, 0, 0, 0]}\n"
           "task:\n  kind: random_pose\n  count: 3\n"
           "  distribution: {translation_m: {min: 0.01, max: 0.05}}\n");
}

}  // namespace
}  // namespace vs
