// Targets of N points (scene/target.h, spec key target:): the shapes' points, the fitted plane
// of a target given as points against the plane it was built on, the spec keys read and
// written back, each refused with file:line:column when wrong, and the homography study on 8
// and 16 points, where the Ceres refinement must lower the transfer error it minimizes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <yaml-cpp/yaml.h>

#include "homography/study.h"
#include "scene/task.h"
#include "spec/spec_yaml.h"
#include "spec_parse_helpers.h"
#include "sweep/sweep.h"

namespace vs {
namespace {

using spec::test::all_errors;
using spec::test::parse_ok;
using spec::test::one_error;

const std::string kServo = "name: s\ntask: {magnitudes: 30}\ncontrollers: [ibvs, pcsh]\n";
const std::string kStudy = "name: h\ntask: {kind: feature_rotation, magnitudes: 30}\n"
                           "study: homography\n";

TEST(Target, ThePaperSquareIsUnchanged) {
  const Target t;
  EXPECT_EQ(t.size(), 4);
  EXPECT_TRUE(t.planar());
  EXPECT_EQ(t.normal_goal(), Eigen::Vector3d::UnitZ());
  EXPECT_EQ(t.distance_goal_m(), 1.4);
  const TargetPoints P = t.all_points_goal();
  ASSERT_EQ(P.cols(), 4);
  EXPECT_EQ(Points3(P), t.points_goal());
}

TEST(Target, GridAndCircle) {
  Target t;
  t.points_target_m = Target::square_grid(0.1, 4);
  ASSERT_EQ(t.size(), 16);
  EXPECT_EQ(t.points_target_m.col(0), Eigen::Vector3d(-0.1, -0.1, 0));
  EXPECT_EQ(t.points_target_m.col(3), Eigen::Vector3d(0.1, -0.1, 0));
  EXPECT_EQ(t.points_target_m.col(15), Eigen::Vector3d(0.1, 0.1, 0));
  EXPECT_NEAR(t.points_target_m(0, 1), -0.1 + 0.2 / 3, 1e-17);
  EXPECT_TRUE(t.planar());
  EXPECT_NEAR((t.normal_goal() - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-15);
  EXPECT_NEAR(t.distance_goal_m(), 1.4, 1e-15);

  t.points_target_m = Target::circle(0.05, 8);
  ASSERT_EQ(t.size(), 8);
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(t.points_target_m.col(k).norm(), 0.05, 1e-17);
  EXPECT_EQ(t.points_target_m.col(0), Eigen::Vector3d(0.05, 0, 0));
  EXPECT_NEAR(t.points_target_m(1, 2), 0.05, 1e-17);  // a quarter turn: +y (down in the image)
}

TEST(Target, FittedPlaneOfTiltedPointsIsThePlaneTheyWereBuiltOn) {
  // Six points on the plane through c with normal n (tilted 30 deg about x, then 20 about y).
  const Eigen::Vector3d n_true =
      (rotation(Eigen::Vector3d::UnitY(), 0.35) * rotation(Eigen::Vector3d::UnitX(), 0.52))
          .col(2);
  const Eigen::Vector3d u = n_true.unitOrthogonal(), v = n_true.cross(u);
  const Eigen::Vector3d c(0.02, -0.01, 0.05);  // target frame
  Target t;
  t.depth_m = 1.0;
  t.points_target_m.resize(3, 6);
  const double a[6][2] = {{0, 0}, {0.1, 0}, {0, 0.1}, {0.1, 0.07}, {-0.05, 0.1}, {-0.1, -0.03}};
  for (int i = 0; i < 6; ++i) t.points_target_m.col(i) = c + a[i][0] * u + a[i][1] * v;
  ASSERT_TRUE(t.planar());
  const Eigen::Vector3d n = t.normal_goal();
  const Eigen::Vector3d c_goal = c + Eigen::Vector3d(0, 0, 1.0);
  const double d_true = std::abs(n_true.dot(c_goal));
  EXPECT_LT(std::min((n - n_true).norm(), (n + n_true).norm()), 1e-12);
  EXPECT_NEAR(t.distance_goal_m(), d_true, 1e-12);
  EXPECT_GT(t.distance_goal_m(), 0);
  // Every point on n^T X = d.
  const TargetPoints P = t.all_points_goal();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(n.dot(P.col(i)), t.distance_goal_m(), 1e-12);

  // One point 1 mm off the plane: not planar, and the plane is then the target frame's z = 0.
  t.points_target_m.col(5) += 1e-3 * n_true;
  EXPECT_FALSE(t.planar());
  EXPECT_EQ(t.normal_goal(), Eigen::Vector3d::UnitZ());
  EXPECT_EQ(t.distance_goal_m(), 1.0);
}

TEST(TargetSpec, ShapesReadAndWrittenBack) {
  const spec::Spec g = parse_ok(kStudy + "target: {depth_m: 1.2, square: {half_size_m: 0.05, "
                                         "n_per_side: 4}}\n");
  EXPECT_EQ(g.target.shape, spec::TargetShape::kGrid);
  const Target tg = target_of(g);
  EXPECT_EQ(tg.size(), 16);
  EXPECT_EQ(tg.all_points_goal().col(15), Eigen::Vector3d(0.05, 0.05, 1.2));
  const spec::Spec g2 = parse_ok(spec::to_yaml_string(g));
  EXPECT_EQ(g2.target.shape, spec::TargetShape::kGrid);
  EXPECT_EQ(spec::to_yaml_string(g2), spec::to_yaml_string(g));
  EXPECT_EQ(spec::to_yaml_string(g).find("half_size_m: 0.1"), std::string::npos);

  const spec::Spec c = parse_ok(kStudy + "target: {circle: {n: 8}}\n");
  EXPECT_EQ(target_of(c).size(), 8);
  EXPECT_NEAR(target_of(c).all_points_goal().col(0).x(), 0.1, 1e-17);  // radius_m default
  EXPECT_EQ(parse_ok(spec::to_yaml_string(c)).target.shape, spec::TargetShape::kCircle);

  const spec::Spec p = parse_ok(kServo + "target:\n  points: [[-0.1, -0.1, 0], [0.1, -0.1, 0.05], "
                                         "[0.1, 0.1, 0], [-0.1, 0.1, 0.05]]\n");
  const Target tp = target_of(p);
  EXPECT_EQ(tp.size(), 4);
  EXPECT_FALSE(tp.planar());
  EXPECT_EQ(tp.points_goal().col(1), Eigen::Vector3d(0.1, -0.1, 1.45));
  const spec::Spec p2 = parse_ok(spec::to_yaml_string(p));
  EXPECT_EQ(p2.target.points, p.target.points);

  // The paper's square writes no shape key.
  const std::string plain = spec::to_yaml_string(parse_ok(kServo));
  const YAML::Node written = YAML::Load(plain)["target"];
  ASSERT_TRUE(written.IsMap());
  EXPECT_FALSE(written["square"] || written["circle"] || written["points"]);
  EXPECT_TRUE(written["half_size_m"]);
}

TEST(TargetSpec, FourCustomPointsRunTheServoLoop) {
  // A non-planar 4-point target with IBVS and PC&SH (which need no plane): the episode sees
  // those points, and IBVS converges from a 30 deg rotation about the optical axis.
  spec::Spec s = parse_ok(kServo + "target:\n  points: [[-0.1, -0.1, 0], [0.1, -0.1, 0.05], "
                                   "[0.1, 0.1, 0], [-0.1, 0.1, 0.05]]\n"
                                   "noise: {sigma_px: 0, trials: 1}\n");
  const SweepPlan plan = make_plan(s);
  EXPECT_EQ(plan.setup.episode.target.points_goal().col(1), Eigen::Vector3d(0.1, -0.1, 1.45));
  SweepRunOptions one;
  one.threads = 1;
  const SweepOutput out = run_sweep(plan, one);
  ASSERT_EQ(out.results.size(), 2u);
  EXPECT_EQ(out.results[0].outcome, Outcome::kConverged);
}

TEST(TargetSpec, ErrorsNameFileLineColumn) {
  EXPECT_EQ(one_error(kStudy + "target: {square: {n_per_side: 3}, circle: {n: 8}}\n"),
            "t.yaml:4:43: target.circle: target.circle and target.square both give the "
            "target's points (expected one of target.square, target.circle, target.points)");
  EXPECT_EQ(one_error(kStudy + "target: {half_size_m: 0.2, square: {n_per_side: 3}}\n"),
            "t.yaml:4:23: target.half_size_m: target.half_size_m is the paper's square; with "
            "target.square it is not used (expected no target.half_size_m (target.square has "
            "its own half_size_m))");
  EXPECT_EQ(one_error(kStudy + "target: {square: {n_per_side: 9}}\n"),
            "t.yaml:4:31: target.square.n_per_side: 9 is out of range (expected an integer in "
            "3..8)");
  EXPECT_EQ(one_error(kStudy + "target: {square: {half_size_m: 0.1}}\n"),
            "t.yaml:4:18: target.square.n_per_side: missing required key 'n_per_side' (expected "
            "an integer in 3..8)");
  EXPECT_EQ(one_error(kStudy + "target: {circle: {n: 3}}\n"),
            "t.yaml:4:22: target.circle.n: 3 is out of range (expected an integer in 4..64)");
  EXPECT_EQ(one_error(kStudy + "target: {circle: {n: 8, radius_m: 0}}\n"),
            "t.yaml:4:35: target.circle.radius_m: 0 is out of range (expected a number in 1e-06..1000)");
  EXPECT_EQ(one_error(kStudy + "target: {points: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}\n"),
            "t.yaml:4:18: target.points: 3 points (expected a list of 4 to 64 points [x, y, z] "
            "(m, target frame))");
  EXPECT_EQ(one_error(kStudy + "target: {points: [[0, 0, 0], [0.1, 0], [0, 0.1, 0], "
                               "[0.1, 0.1, 0]]}\n"),
            "t.yaml:4:30: target.points[1]: wrong length: got 2 values (expected a point "
            "[x, y, z] of 3 numbers (m))");
  EXPECT_EQ(one_error(kStudy + "target: {points: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, x], "
                               "[0.1, 0.1, 0]]}\n"),
            "t.yaml:4:52: target.points[2][2]: wrong type: got 'x' (expected a number in -1000..1000)");
  EXPECT_EQ(one_error(kStudy + "target: {points: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, -2], "
                               "[0.1, 0.1, 0]]}\n"),
            "t.yaml:4:43: target.points[2]: point 2 is at z = -0.6 m in the goal frame "
            "(target.depth_m + z): not in front of the goal camera (expected target.depth_m + "
            "z > 0 for every point)");
  EXPECT_EQ(one_error(kStudy + "target: {points: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], "
                               "[0.1, 0, 0]]}\n"),
            "t.yaml:4:56: target.points[3]: point 3 is point 1 again (expected distinct points "
            "(more than 1e-9 m apart))");
  EXPECT_EQ(one_error(kStudy + "target: {points: [[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], "
                               "[0.3, 0, 0]]}\n"),
            "t.yaml:4:18: target.points: the points lie on one line (expected points that span "
            "a plane or space)");
  EXPECT_EQ(one_error(kStudy + "target: {points: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], "
                               "[0.1, 0.1, 0.1]]}\n"),
            "t.yaml:4:18: target.points: the homography study needs a planar target: these "
            "points are not on one plane (expected points on one plane)");
  EXPECT_EQ(parse_ok(kServo + "target: {square: {n_per_side: 3}}\n").target.square.n_per_side, 3);
  EXPECT_EQ(one_error("name: s\ntask: {magnitudes: 30}\ncontrollers: [ibvs, {name: h2, law: "
                      "hvs}]\ntarget: {points: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], "
                      "[0.1, 0.1, 0.1]]}\n"),
            "t.yaml:4:18: target.points: controller 'h2' (law hvs) estimates the homography of "
            "the target's plane: these points are not on one plane (expected a planar target, "
            "or only ibvs, pcsh and plugin laws)");
  EXPECT_EQ(parse_ok(kServo + "target: {circle: {n: 4}}\nplant: {kind: puma560}\n").target.circle.n,
            4);
  EXPECT_EQ(one_error(kServo + "target: {points: [[0, 0, 0], [0.02, 0, 0], [0, 0.02, 0], "
                               "[0.02, 0.02, 0.01]]}\nplant: {kind: puma560}\n"),
            "t.yaml:4:18: target.points: the puma560 work cell renders each point as a dot on "
            "the target's plane: these points are not on one plane (expected points on one "
            "plane with plant.kind: puma560)");
  EXPECT_EQ(one_error(kStudy + "controllers: [hvs]\n"),
            "t.yaml:4:14: controllers: controllers is only used with study: servo (expected "
            "study: servo, or no controllers)");
  EXPECT_EQ(one_error("name: s\ntask: {magnitudes: 30}\n"),
            "t.yaml:1:1: controllers: missing required key 'controllers' (expected a list of "
            "controller names)");
}

// The homography study on 8 (circle) and 16 (4x4 grid) points under 0.5 px noise: the DLT no
// longer interpolates, and the refinement, which minimizes the symmetric transfer error to the
// measured points, must lower that error in every trial (LM starts from the DLT and keeps it
// only if it does not get worse). It does not follow that the motion is closer to the truth:
// the goal points are noise-free, so the symmetric cost also weighs residuals in the exact goal
// image; in the study, refined's mean rotation, translation and normal errors are 16-25 % higher
// than the linear DLT's and its true transfer error 3-4 % higher (docs/CONTROLLERS.md, homography
// study), so nothing about them is asserted here (homography_test.cpp's HomographyRefineTransfer
// compares the refinements against the truth).
TEST(HomographyStudyN, RefinementBeatsTheLinearDltOnEightAndSixteenPoints) {
  for (int shape = 0; shape < 2; ++shape) {
    HomographyStudyConfig cfg;
    cfg.target.points_target_m =
        shape == 0 ? Target::circle(0.1, 8) : Target::square_grid(0.1, 4);
    cfg.methods = {HomographyMethod::kLinear, HomographyMethod::kRefined};
    cfg.sigmas_px = {0.5};
    cfg.trials = 60;
    Task task;
    task.kind = TaskKind::kFeatureRotation;
    for (double m : {20.0, 40.0, 60.0})
      cfg.poses.push_back({"feature_rotation", m, initial_camera_pose(task, m, cfg.target)});
    const std::vector<HomographyStudyRow> rows = run_homography_study(cfg);
    ASSERT_EQ(rows.size(), 3u * 60u * 2u);
    int lower = 0;
    for (size_t i = 0; i < rows.size(); i += 2) {
      const HomographyStudyRow &l = rows[i], &r = rows[i + 1];
      ASSERT_EQ(l.method, HomographyMethod::kLinear);
      ASSERT_EQ(r.method, HomographyMethod::kRefined);
      ASSERT_FALSE(l.failed || r.failed);
      EXPECT_LE(r.transfer_error_px, l.transfer_error_px + 1e-12);
      lower += r.transfer_error_px < l.transfer_error_px - 1e-9;
      EXPECT_TRUE(std::isfinite(r.rotation_error_deg) && std::isfinite(r.translation_error));
    }
    SCOPED_TRACE(shape == 0 ? "circle of 8" : "4x4 grid");
    EXPECT_EQ(lower, 180);  // strictly lower in every trial
  }
}

}  // namespace
}  // namespace vs
