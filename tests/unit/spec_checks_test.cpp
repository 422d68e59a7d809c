// The checks across a spec's keys against first principles: the lens' undistortion round trip
// over the image, the feature rotation about the points' centroid, random poses drawn once per
// process and shared, and the expectations' selections looked up in sorted lists.
#include <gtest/gtest.h>

#include <cmath>

#include "camera/lens_check.h"
#include "geometry/angles.h"
#include "scene/task.h"
#include "spec/checks.h"
#include "spec/expectations.h"
#include "sweep/sweep.h"
#include "spec_parse_helpers.h"

namespace vs {
namespace {

using spec::test::parse_ok;

Intrinsics square_image(int side, double focal_px) {
  Intrinsics K;
  K.focal_px = focal_px;
  K.u0_px = K.v0_px = 0.5 * (side - 1);
  K.width_px = K.height_px = side;
  return K;
}

TEST(UndistortionRoundTrip, AConvergingLensComesBackToAMillionthOfAPixel) {
  const Lens lens(square_image(640, 800), Distortion{-0.28, 0.07, 0.001, -0.0015, 0.0}, true);
  const UndistortionRoundTrip trip = undistortion_round_trip(lens, Eigen::Matrix3Xd(3, 0));
  EXPECT_GT(trip.points, 360 * 32 / 2);  // the rays' points (those on the image) were tried
  EXPECT_LT(trip.worst_px, 1e-6);
}

TEST(UndistortionRoundTrip, StrongDistortionOverAWideImageDoesNotConverge) {
  // k1 = 100 over a 2000 px image at 780 px: the corner's ideal point is at r ~ 0.26, where
  // k1 r^2 ~ 7 and OpenCV's fixed-point iteration r <- r_d / (1 + k1 r^2) diverges.
  const Lens radial(square_image(2000, 780), Distortion{100, 0, 0, 0, 0}, true);
  const UndistortionRoundTrip k1 = undistortion_round_trip(radial, Eigen::Matrix3Xd(3, 0));
  EXPECT_GT(k1.worst_px, 1.0);
  // Its own distortion then sends the undistorted pixel elsewhere: the failure is real, not of
  // the check (the worst pixel is on the image).
  EXPECT_TRUE(radial.on_image(k1.worst_image_px));
  const Lens tangential(square_image(2000, 780), Distortion{0, 0, 1, 0, 0}, true);
  EXPECT_FALSE(undistortion_round_trip(tangential, Eigen::Matrix3Xd(3, 0)).worst_px <= 1e-3);
  // No distortion: nothing to invert.
  const Lens pinhole(square_image(2000, 780), Distortion{}, true);
  EXPECT_EQ(undistortion_round_trip(pinhole, Eigen::Matrix3Xd(3, 0)).worst_px, 0.0);
}

TEST(UndistortionRoundTrip, TheGivenPointsAreTriedToo) {
  // A mild lens converges near the centre; the rays find the edge, and a point given
  // explicitly (the goal's) is among those tried when the camera images it.
  const Lens lens(square_image(640, 800), Distortion{-0.1, 0, 0, 0, 0}, true);
  Eigen::Matrix3Xd P(3, 2);
  P << 0.01, 10, 0.02, 0, 1, 1;  // the second is off the image: not tried
  const int rays_only = undistortion_round_trip(lens, Eigen::Matrix3Xd(3, 0)).points;
  EXPECT_EQ(undistortion_round_trip(lens, P).points, rays_only + 1);
}

TEST(FeatureRotation, RotatesTheTargetAboutTheCentroidOfItsPoints) {
  // Points off the optical axis and off the target frame's z = 0: their plane is z = 1.6 in
  // the goal frame, their centroid (0.3, -0.2, 1.6).
  Target target;
  target.depth_m = 1.4;
  target.points_target_m.resize(3, 4);
  target.points_target_m << 0.2, 0.4, 0.4, 0.2, -0.3, -0.3, -0.1, -0.1, 0.2, 0.2, 0.2, 0.2;
  Task task;
  task.kind = TaskKind::kFeatureRotation;
  for (char axis : {'x', 'y'}) {
    task.feature_axis = axis;
    const Pose T = initial_camera_pose(task, 30, target);
    const TargetPoints P_goal = target.all_points_goal();
    const TargetPoints P_cam = points_in_camera(P_goal, T);
    const Eigen::Vector3d c = P_goal.rowwise().mean();
    // The camera sees the target rotated about the axis through c: c stays where it was,
    // every point is c + Rf (P - c).
    const Eigen::Matrix3d Rf = rotation(axis == 'x' ? Eigen::Vector3d::UnitX()
                                                    : Eigen::Vector3d::UnitY(), rad_from_deg(30));
    EXPECT_LT((P_cam.rowwise().mean() - c).norm(), 1e-12);
    for (int i = 0; i < 4; ++i)
      EXPECT_LT((P_cam.col(i) - (c + Rf * (P_goal.col(i) - c))).norm(), 1e-12);
  }
  // The paper's square: about its centre (0, 0, depth_m) on the optical axis, as before.
  Target square;
  task.feature_axis = 'y';
  const Pose T = initial_camera_pose(task, 30, square);
  const Eigen::Vector3d c(0, 0, square.depth_m);
  const Eigen::Matrix3d Rf = rotation(Eigen::Vector3d::UnitY(), rad_from_deg(30));
  EXPECT_EQ(T.t, c - Rf.transpose() * c);
}

TEST(RandomPoses, ValidationTheRunAndPosesCsvShareOneDraw) {
  const spec::Spec s = parse_ok(
      "name: r\nseed: 29\ncontrollers: [ibvs]\n"
      "camera: {image_size_px: [640, 480], principal_point_px: [319.5, 239.5]}\n"
      "task: {kind: random_pose, count: 50, distribution: {translation_m: {max: 0.3}, "
      "rotation_deg: {max: 30}}}\n");
  const int after_validation = spec::detail::spec_pose_draws();
  const Task task = task_of(s);
  const std::string csv = initial_poses_csv(s);
  const SweepPlan plan = make_plan(s);
  EXPECT_EQ(spec::detail::spec_pose_draws(), after_validation);
  ASSERT_EQ(task.poses.size(), 50u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 51);
  // Anything the draw reads changes it: another seed is another draw, with other poses.
  spec::Spec other = s;
  other.seed = 30;
  EXPECT_NE(spec::random_poses_of(other).poses[0].t, task.poses[0].t);
  EXPECT_EQ(spec::detail::spec_pose_draws(), after_validation + 1);
  // And back: the first spec's poses again, as drawn the first time.
  EXPECT_EQ(spec::random_poses_of(s).poses[49].t, task.poses[49].t);
}

spec::EpisodeRow row(const std::string& controller, double magnitude, double sigma_px) {
  spec::EpisodeRow r;
  r.controller = controller;
  r.task = "optical_axis_rotation";
  r.depth = "true";
  r.magnitude = magnitude;
  r.sigma_px = sigma_px;
  r.outcome = "converged";
  return r;
}

TEST(Expectations, SelectionsOfUnsortedListsMatchAsTheFilterDoes) {
  spec::Expectation e;
  e.id = "e";
  e.kind = spec::Expectation::Kind::kOutcome;
  e.outcome = {"success"};
  e.where.controller = {"kd", "ibvs"};
  e.where.magnitude.values = {150, 30, 0.3};  // unsorted, as a spec may list them
  e.where.sigma_px.values = {0.8, 0.1};
  std::vector<spec::EpisodeRow> rows;
  for (const std::string c : {"ibvs", "hvs", "kd"})
    for (double m : {0.1 + 0.2, 30.0, 60.0, 150.0 * (1 + 5e-10), 150.0 * (1 + 5e-9)})
      for (double s : {0.1, 0.5, 0.8}) rows.push_back(row(c, m, s));
  const std::vector<spec::Verdict> v = spec::evaluate({e}, rows);
  ASSERT_EQ(v.size(), 1u);
  // Every row ValueFilter::matches selects, and no other: 2 controllers x 3 magnitudes (0.3
  // within round-off, 30, 150 within 1e-9) x 2 sigmas.
  int expected = 0;
  for (const spec::EpisodeRow& r : rows)
    expected += (r.controller != "hvs") && e.where.magnitude.matches(r.magnitude) &&
                e.where.sigma_px.matches(r.sigma_px);
  EXPECT_EQ(expected, 12);
  EXPECT_EQ(v[0].selected, expected);
}

}  // namespace
}  // namespace vs
