// The servo loop on targets of N points: every law converges from a small displacement on an
// 8-point circle and a 3 x 3 grid (and IBVS and PC&SH on a target that is not planar); the
// N-point sensor, metrics, halting rules and PC&SH's area against first principles; the
// run-time-N types on the paper's 4 points equal to its fixed-size ones digit for digit; the
// options that name a point checked against the target's N.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "camera/rendered_camera.h"
#include "camera/sensor.h"
#include "control/controller.h"
#include "control/interaction_matrix.h"
#include "control/pcsh_area.h"
#include "episode/episode.h"
#include "episode/halting.h"
#include "episode/metrics.h"
#include "geometry/angles.h"
#include "plant/kinematic_plant.h"
#include "scene/target.h"
#include "spec_parse_helpers.h"
#include "test_camera.h"

namespace vs {
namespace {

using spec::test::one_error;
using spec::test::parse_ok;

Target circle8() {
  Target t;
  t.points_target_m = Target::circle(0.1, 8);
  return t;
}
Target grid3x3() {
  Target t;
  t.points_target_m = Target::square_grid(0.1, 3);
  return t;
}
// Eight points off one plane: a square at z = 0 and a smaller one 5 cm behind it.
Target not_planar() {
  Target t;
  t.points_target_m = TargetPoints(3, 8);
  t.points_target_m << -0.1, 0.1, 0.1, -0.1, -0.05, 0.05, 0.05, -0.05,
                       -0.1, -0.1, 0.1, 0.1, -0.05, -0.05, 0.05, 0.05,
                        0, 0, 0, 0, 0.05, 0.05, 0.05, 0.05;
  return t;
}

// A small displacement on every axis: 4 cm and 5 deg about a general axis.
Pose small_displacement() {
  Pose T;
  T.t = Eigen::Vector3d(0.03, -0.02, 0.02);
  T.R = rotation(Eigen::Vector3d(0.4, -0.3, 0.85).normalized(), 5 * M_PI / 180);
  return T;
}

// Keeps every iteration's features, as observers see them.
struct Recorder final : EpisodeObserver {
  std::vector<IterationState> states;
  void on_iteration(const IterationState& s) override { states.push_back(s); }
};

EpisodeResult run(const std::string& law, const Target& target, const Pose& T0, DepthMode depth,
                  double sigma_px = 0, Recorder* rec = nullptr) {
  ControllerOptions o;
  o.gains = Gains::Constant(0.15);
  const std::unique_ptr<Controller> c = make_controller(law, o);
  EXPECT_NE(c, nullptr) << law;
  if (!c) return {};
  KinematicPlant plant;
  IdealCamera camera(Intrinsics(), sigma_px);
  Episode ep;
  ep.controller = law;
  ep.depth = depth;
  ep.seed = 11;
  ep.T_goal_cam_initial = T0;
  EpisodeSetup setup;
  setup.target = target;
  return run_episode(ep, setup, *c, plant, camera, rec);
}

TEST(NPointLoop, EveryLawConvergesFromASmallDisplacementOnEightAndNinePoints) {
  for (const auto& [name, target] : {std::pair{"circle of 8", circle8()},
                                      std::pair{"3 x 3 grid", grid3x3()}})
    for (const char* law : {"ibvs", "hvs", "2.5d", "kd", "pcsh"})
      for (DepthMode d : {DepthMode::kTrue, DepthMode::kGoal}) {
        Recorder rec;
        const EpisodeResult r = run(law, target, small_displacement(), d, 0, &rec);
        EXPECT_EQ(r.outcome, Outcome::kConverged)
            << law << " on the " << name << ", " << depth_name(d) << ": " << outcome_name(r.outcome)
            << " after " << r.iterations << ", error " << r.final_error_px << " px";
        EXPECT_LT(r.final_error_px, 1.0) << law << " on the " << name;
        // The loop ran on every point of the target.
        ASSERT_FALSE(rec.states.empty());
        EXPECT_EQ(rec.states.back().measured_px.cols(), target.size()) << law;
        // A small start is undone in a few gain times (1 / 0.15 iterations each), not timed out.
        EXPECT_LT(r.iterations, 120) << law << " on the " << name;
      }
}

TEST(NPointLoop, IbvsAndPcshConvergeOnATargetThatIsNotPlanar) {
  ASSERT_FALSE(not_planar().planar());
  for (const char* law : {"ibvs", "pcsh"}) {
    const EpisodeResult r = run(law, not_planar(), small_displacement(), DepthMode::kTrue);
    EXPECT_EQ(r.outcome, Outcome::kConverged) << law << ": " << outcome_name(r.outcome);
  }
}

TEST(NPointLoop, NoiseOnNPointsIsSurvivedAndAveragedDown) {
  // With 0.4 px of noise on 9 points the laws still end within the noise (steady or
  // converged), and the true error ends far below the measured one's threshold.
  for (const char* law : {"ibvs", "hvs", "2.5d", "kd", "pcsh"}) {
    const EpisodeResult r = run(law, grid3x3(), small_displacement(), DepthMode::kTrue, 0.4);
    EXPECT_TRUE(r.outcome == Outcome::kConverged || r.outcome == Outcome::kSteady)
        << law << ": " << outcome_name(r.outcome);
    EXPECT_LT(r.final_true_error_px, 1.0) << law;
  }
}

// The metrics of an N-point episode, recomputed from what the observer saw: the mean error
// over all N points at the last iteration, the largest distance of any point from the principal
// point, the feature path summed over the points, and the iterations.
TEST(NPointLoop, MetricsAreOverAllNPoints) {
  Recorder rec;
  const EpisodeResult r = run("ibvs", grid3x3(), small_displacement(), DepthMode::kTrue, 0.3, &rec);
  ASSERT_GE(rec.states.size(), 3u);
  const IterationState& last = rec.states.back();
  ASSERT_EQ(last.measured_px.cols(), 9);
  double mean = 0;
  for (int i = 0; i < 9; ++i) mean += (last.measured_px.col(i) - last.goal_px.col(i)).norm() / 9;
  EXPECT_NEAR(r.final_error_px, mean, 1e-12);
  double radius = 0, path = 0;
  for (size_t k = 0; k < rec.states.size(); ++k) {
    for (int i = 0; i < 9; ++i) {
      radius = std::max(radius, rec.states[k].measured_px.col(i).norm());  // principal point 0
      if (k > 0) path += (rec.states[k].true_px.col(i) - rec.states[k - 1].true_px.col(i)).norm();
    }
  }
  EXPECT_NEAR(r.max_feature_radius_px, radius, 1e-9);
  EXPECT_NEAR(r.feature_path_length_px, path, 1e-9 * path);
  EXPECT_EQ(r.iterations, static_cast<int>(rec.states.size()) - 1);
}

TEST(NPointSensor, ProjectsEveryPointAndLosesTheOneOffTheImage) {
  Intrinsics K;
  K.width_px = 640;
  K.height_px = 480;
  K.u0_px = 319.5;
  K.v0_px = 239.5;
  IdealCamera cam(Lens(K, Distortion{}, true), NoiseModel{});
  const Target t = grid3x3();
  TargetPoints P = t.all_points_goal();
  FeaturesN truth, measured;
  ASSERT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kOk);
  ASSERT_EQ(truth.cols(), 9);
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(truth(0, i), 780 * P(0, i) / P(2, i) + 319.5, 1e-12);
    EXPECT_NEAR(truth(1, i), 780 * P(1, i) / P(2, i) + 239.5, 1e-12);
  }
  // Point 8 (bottom right) moved 0.5 m to the right is at u = 654 px, off the 640 px image.
  P(0, 8) += 0.5;
  EXPECT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kFeatureLost);
}

// The work cell's camera renders a dot per point of a 3 x 3 grid and finds each: fronto-parallel
// discs project to circles centred on their centres' images, so every centroid lands on the
// exact projection (within the tenth of a pixel the 4-dot test holds it to).
TEST(NPointSensor, TheRenderedCameraFindsEveryDotOfAGrid) {
  const Intrinsics K = test::experiment_camera();
  RenderedCamera cam(K);  // dots of 4 mm radius: 8 px at 0.6 m; the grid's pitch is 51 px
  cam.reset(1);
  Target t;
  t.depth_m = 0.6;
  t.points_target_m = Target::square_grid(0.0254, 3);
  Pose T;
  T.t = Eigen::Vector3d(0.011, -0.004, 0.03);
  const TargetPoints P = points_in_camera(t.all_points_goal(), T);
  FeaturesN truth, measured;
  ASSERT_EQ(cam.measure(P, &truth, &measured), SenseStatus::kOk);
  ASSERT_EQ(measured.cols(), 9);
  for (int i = 0; i < 9; ++i) EXPECT_LT((measured.col(i) - truth.col(i)).norm(), 0.1) << i;
  // Two dots pushed onto one another merge into one blob: eight blobs for nine points, lost.
  TargetPoints Q = P;
  Q.col(1) = Q.col(0) + Eigen::Vector3d(0.002, 0, 0);
  EXPECT_EQ(cam.measure(Q, &truth, &measured), SenseStatus::kFeatureLost);
}

// The run-time-N types on the paper's 4 points give its fixed-size results digit for digit:
// the sensor (noise draws included), the metrics and the halting rules.
TEST(NPointLoop, RunTimeNOnFourPointsIsTheFixedSizePathDigitForDigit) {
  const Target paper;
  Pose T = small_displacement();
  const Points3 P4 = points_in_camera(paper.points_goal(), T);
  const Points3N PN = P4;
  NoiseModel noise;
  noise.sigma_px = 0.7;
  Features t4, m4;
  FeaturesN tN, mN;
  Intrinsics K;  // a finite image with distortion: the on-image checks and the lens both run
  K.width_px = 2000;
  K.height_px = 2000;
  K.u0_px = K.v0_px = 999.5;
  IdealCamera a2(Lens(K, Distortion{0.01, 0, 0, 0, 0}, true), noise), b2 = a2;
  a2.reset(5);
  b2.reset(5);
  ASSERT_EQ(a2.measure(P4, &t4, &m4), SenseStatus::kOk);
  ASSERT_EQ(b2.measure(PN, &tN, &mN), SenseStatus::kOk);
  for (int i = 0; i < 4; ++i)
    for (int r = 0; r < 2; ++r) {
      EXPECT_EQ(t4(r, i), tN(r, i));
      EXPECT_EQ(m4(r, i), mN(r, i));
    }

  const Features g4 = a2.noise_free(paper.points_goal());
  const FeaturesN gN = g4;
  MetricSampleOf<kNumPoints> s4;
  MetricSampleOf<Eigen::Dynamic> sN(4);
  s4.T_goal_cam = sN.T_goal_cam = T;
  s4.imaged = sN.imaged = s4.features_found = sN.features_found = true;
  s4.measured_px = m4;
  sN.measured_px = mN;
  s4.true_px = t4;
  sN.true_px = tN;
  s4.goal_px = g4;
  sN.goal_px = gN;
  s4.principal_point_px = sN.principal_point_px = Eigen::Vector2d(3, -2);
  MetricSampleOf<kNumPoints> p4 = s4;
  MetricSampleOf<Eigen::Dynamic> pN = sN;
  p4.true_px.array() += 1.5;
  pN.true_px.array() += 1.5;
  EpisodeResult r4, rN;
  accumulate_metrics(p4, static_cast<const MetricSampleOf<kNumPoints>*>(nullptr), &r4);
  accumulate_metrics(pN, static_cast<const MetricSampleOf<Eigen::Dynamic>*>(nullptr), &rN);
  accumulate_metrics(s4, &p4, &r4);
  accumulate_metrics(sN, &pN, &rN);
  for (const MetricInfo& m : metric_table())
    EXPECT_EQ(metric_value(r4, m.id), metric_value(rN, m.id)) << m.name;
  EXPECT_GT(r4.feature_path_length_px, 0);

  HaltRules rules;
  rules.converged_px = 0.01;
  HaltMonitor h4(rules), hN(rules);
  const Depths z = P4.row(2).transpose();
  for (int k = 0; k < 10; ++k) {
    const auto o4 = h4.check<kNumPoints>(k, m4, g4, z, 0.1, Intrinsics());
    const auto oN = hN.check<Eigen::Dynamic>(k, mN, gN, DepthsN(z), 0.1, Intrinsics());
    ASSERT_EQ(o4.has_value(), oN.has_value()) << k;
    if (o4) {
      EXPECT_EQ(*o4, *oN);
    }
  }
  EXPECT_EQ(mean_error_px(m4, g4), mean_error_px(mN, gN));
  EXPECT_EQ(max_error_px(m4, g4), max_error_px(mN, gN));
}

// PC&SH's area: the paper's 4-point shoelace sum where the points in order are convex; the
// convex hull where they are not.
TEST(PcshArea, IsTheShoelaceInPointOrderOnTheSquareAndTheHullOnAGrid) {
  Eigen::Matrix<double, 2, 4> sq;
  sq << -0.07, 0.071, 0.069, -0.072,
        -0.068, -0.07, 0.073, 0.071;
  double a = 0;  // the 4-point law's sum, as it was written
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    a += sq(0, i) * sq(1, j) - sq(0, j) * sq(1, i);
  }
  EXPECT_TRUE(convex_in_order(sq));
  EXPECT_EQ(polygon_area_in_order(sq), 0.5 * std::abs(a));
  EXPECT_NEAR(hull_area(sq), 0.5 * std::abs(a), 1e-17);
  // The bow-tie order of the same points is not convex; its hull is the square's.
  Eigen::Matrix<double, 2, 4> bow;
  bow << sq.col(0), sq.col(2), sq.col(1), sq.col(3);
  EXPECT_FALSE(convex_in_order(bow));
  EXPECT_NEAR(hull_area(bow), 0.5 * std::abs(a), 1e-17);
  // The 3 x 3 grid row by row crosses itself; its hull is the outer square (side 0.2), the
  // centre and the edge midpoints add nothing.
  const TargetPoints g = Target::square_grid(0.1, 3);
  NormalizedPointsOf<Eigen::Dynamic> xy = g.topRows<2>();
  EXPECT_FALSE(convex_in_order(xy));
  EXPECT_NEAR(hull_area(xy), 0.04, 1e-15);
  // A regular octagon of radius r, in point order: 2 sqrt(2) r^2 either way.
  const TargetPoints c = Target::circle(0.1, 8);
  xy = c.topRows<2>();
  EXPECT_TRUE(convex_in_order(xy));
  EXPECT_NEAR(polygon_area_in_order(xy), 2 * std::sqrt(2.0) * 0.01, 1e-15);
  EXPECT_NEAR(hull_area(xy), 2 * std::sqrt(2.0) * 0.01, 1e-15);
  // A pentagram's vertices in star order turn one way but go round twice: not convex; the hull
  // is the regular pentagon of radius 1, (5/2) sin(72 deg).
  NormalizedPointsOf<Eigen::Dynamic> star(2, 5);
  for (int k = 0; k < 5; ++k)
    star.col(k) << std::cos(2 * M_PI * 2 * k / 5), std::sin(2 * M_PI * 2 * k / 5);
  EXPECT_FALSE(convex_in_order(star));
  EXPECT_NEAR(hull_area(star), 2.5 * std::sin(2 * M_PI / 5), 1e-12);
}

// The servo loop takes targets of 5 to 64 points; the options that name a point are checked
// against the target's N, at their own key.
TEST(NPointSpec, ServoRunsAnyNAndRefusesAPointTheTargetDoesNotHave) {
  const std::string grid = "name: s\ntask: {magnitudes: 30}\ntarget: {square: {n_per_side: 3}}\n";
  const spec::Spec s = parse_ok(grid + "controllers: [ibvs, hvs, 2.5d, kd, pcsh]\n"
                                "options: {reference_point: 8, angle_points: [0, 8]}\n");
  EXPECT_EQ(s.servo().options.reference_point, 8);
  EXPECT_EQ(one_error(grid + "controllers: [2.5d]\noptions: {reference_point: 9}\n"),
            "t.yaml:5:28: options.reference_point: point 9 is not on the target (the target has "
            "9 points) (expected a point of the target, 0..8)");
  EXPECT_EQ(one_error(grid + "controllers: [{name: p, law: pcsh, options: {angle_points: [2, 9]}}]\n"),
            "t.yaml:4:60: controllers[0].options.angle_points: point 9 is not on the target (the "
            "target has 9 points) (expected two different points of the target, 0..8)");
  EXPECT_EQ(one_error("name: s\ntask: {magnitudes: 30}\ncontrollers: [2.5d]\n"
                      "options: {reference_point: 4}\n"),
            "t.yaml:4:28: options.reference_point: point 4 is not on the target (the target has "
            "4 points) (expected a point of the target, 0..3)");
  EXPECT_EQ(one_error(grid + "controllers: [2.5d]\noptions: {reference_point: 64}\n"),
            "t.yaml:5:28: options.reference_point: 64 is out of range (expected an integer in 0..63)");
}

}  // namespace
}  // namespace vs
