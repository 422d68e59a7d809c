// Homography estimation and decomposition (eqs. 1-2) against ground truth built from the
// scene: initial_camera_pose() + points_in_camera() + the pinhole projection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "camera/features.h"
#include "camera/pinhole.h"
#include "camera/pixel_noise.h"
#include "homography/decompose.h"
#include "homography/estimate.h"
#include "homography/study.h"
#include "homography/tracker.h"
#include "scene/target.h"
#include "scene/task.h"

namespace vs {
namespace {

using Xy = Eigen::Matrix<double, 2, kNumPoints>;

struct Scene {
  Xy goal, current;
  Eigen::Matrix3d R_true;    // R_cur_goal
  Eigen::Vector3d t_true;    // camera centre in the goal frame / d*
  Eigen::Vector3d n_true;
  Eigen::Matrix3d H_true;    // R (I - t n^T / d), eq. (2)
};

// Normalized image points of the target seen from the goal and from T_goal_cam.
Scene make_scene(const Pose& T, const Target& target = Target()) {
  const Intrinsics K;
  const Points3 P = target.points_goal();
  const Points3 Pc = points_in_camera(P, T);
  Scene s;
  for (int i = 0; i < kNumPoints; ++i) {
    s.goal.col(i) = K.normalize(K.project(P.col(i)));
    s.current.col(i) = K.normalize(K.project(Pc.col(i)));
  }
  s.R_true = T.R.transpose();
  s.t_true = T.t / target.distance_goal_m();
  s.n_true = target.normal_goal();
  s.H_true = s.R_true * (Eigen::Matrix3d::Identity() - s.t_true * s.n_true.transpose());
  return s;
}

struct TaskCase {
  TaskKind kind;
  std::vector<double> magnitudes;
};

const std::vector<TaskCase>& all_tasks() {
  static const std::vector<TaskCase> cases = {
      {TaskKind::kOpticalAxisRotation, {30, 90, 150, 179, 181, 210}},
      {TaskKind::kOpticalAxisTranslation, {-1.0, -0.5, -0.1, 0.1, 0.5, 1.0}},
      {TaskKind::kCameraYRotation, {10, 30, 50, 80}},
      {TaskKind::kFeatureRotation, {10, 30, 50, 70, 80}},
  };
  return cases;
}

Pose task_pose(TaskKind k, double mag) {
  Task t;
  t.kind = k;
  return initial_camera_pose(t, mag, Target());
}

TEST(HomographyEstimate, GroundTruthSatisfiesEquationOne) {
  // First principles before any estimator: the H of eq. (2) built from the pose maps the goal
  // points onto the current ones (f ~ H f*), with the depth ratio as the scale.
  const Pose T = task_pose(TaskKind::kFeatureRotation, 40);
  const Scene s = make_scene(T);
  const Points3 Pc = points_in_camera(Target().points_goal(), T);
  for (int i = 0; i < kNumPoints; ++i) {
    const Eigen::Vector3d f = s.H_true * s.goal.col(i).homogeneous();
    EXPECT_LT((f.hnormalized() - s.current.col(i)).norm(), 1e-14);
    EXPECT_NEAR(f.z(), Pc(2, i) / 1.4, 1e-14);  // rho_i = Z_i / Z*_i
  }
}

TEST(HomographyEstimate, AllMethodsExactWithoutNoise) {
  for (const TaskCase& tc : all_tasks())
    for (double mag : tc.magnitudes) {
      const Scene s = make_scene(task_pose(tc.kind, mag));
      for (HomographyMethod m :
           {HomographyMethod::kLinear, HomographyMethod::kRefined, HomographyMethod::kOpenCV}) {
        Eigen::Matrix3d H;
        ASSERT_EQ(estimate_homography(s.goal, s.current, m, &H), HomographyStatus::kOk)
            << task_name(tc.kind) << " " << mag << " " << homography_method_name(m);
        // Euclidean scale and sign: H itself, not a multiple of it.
        EXPECT_LT((H - s.H_true).cwiseAbs().maxCoeff(), m == HomographyMethod::kOpenCV ? 1e-6 : 1e-9)
            << task_name(tc.kind) << " " << mag << " " << homography_method_name(m) << "\n"
            << H << "\nvs\n" << s.H_true;
        // OpenCV converts the points to 32-bit floats: its exact solution is exact to float
        // precision (6e-8 relative to the largest coordinate, times a small factor), not double.
        const double scale = std::max(1.0, s.current.cwiseAbs().maxCoeff());
        const double tol_px = m == HomographyMethod::kOpenCV ? 1e-6 * 780.0 * scale : 1e-8;
        EXPECT_LT(symmetric_transfer_error(H, s.goal, s.current) * 780.0, tol_px);
      }
    }
}

TEST(HomographyEstimate, MethodNamesRoundTrip) {
  for (HomographyMethod m :
       {HomographyMethod::kLinear, HomographyMethod::kRefined, HomographyMethod::kOpenCV}) {
    HomographyMethod back;
    ASSERT_TRUE(parse_homography_method(homography_method_name(m), &back));
    EXPECT_EQ(back, m);
  }
  HomographyMethod x;
  EXPECT_FALSE(parse_homography_method("svd", &x));
  FirstNormal f;
  EXPECT_TRUE(parse_first_normal("goal_normal", &f));
  EXPECT_EQ(f, FirstNormal::kGoalNormal);
  EXPECT_FALSE(parse_first_normal("previous", &f));
}

TEST(HomographyEstimate, DegenerateInputsReportedNotThrown) {
  const Scene s = make_scene(task_pose(TaskKind::kFeatureRotation, 30));
  for (HomographyMethod m :
       {HomographyMethod::kLinear, HomographyMethod::kRefined, HomographyMethod::kOpenCV}) {
    Eigen::Matrix3d H;
    Xy c = s.current;
    c.col(2) = 0.5 * (c.col(1) + c.col(3));  // three collinear points
    EXPECT_EQ(estimate_homography(s.goal, c, m, &H), HomographyStatus::kDegenerate);
    c = s.current;
    c.col(1) = c.col(0);  // coincident points
    EXPECT_EQ(estimate_homography(s.goal, c, m, &H), HomographyStatus::kDegenerate);
    c = s.current;
    c(0, 3) = std::nan("");
    EXPECT_EQ(estimate_homography(s.goal, c, m, &H), HomographyStatus::kDegenerate);
    c.setZero();  // everything at one point
    EXPECT_EQ(estimate_homography(s.goal, c, m, &H), HomographyStatus::kDegenerate);
    // The target seen edge-on (feature rotation 90 deg): all four points on one line.
    const Scene edge = make_scene(task_pose(TaskKind::kFeatureRotation, 90));
    EXPECT_EQ(estimate_homography(edge.goal, edge.current, m, &H), HomographyStatus::kDegenerate)
        << homography_method_name(m);
  }
}

void expect_motion_near(const PlanarMotion& m, const Scene& s, double tol, const std::string& what) {
  // Frobenius distance, not acos of the trace, which cannot resolve angles below ~3e-8 rad.
  EXPECT_LT((m.R - s.R_true).norm(), tol) << what;
  EXPECT_LT((m.t_over_d - s.t_true).norm(), tol) << what << " t/d " << m.t_over_d.transpose()
                                                 << " vs " << s.t_true.transpose();
  EXPECT_LT((m.n - s.n_true).norm(), tol) << what << " n " << m.n.transpose();
}

TEST(HomographyDecompose, RecoversMotionForAllTasksWithoutNoise) {
  for (const TaskCase& tc : all_tasks())
    for (double mag : tc.magnitudes) {
      const std::string what = std::string(task_name(tc.kind)) + " " + std::to_string(mag);
      const Scene s = make_scene(task_pose(tc.kind, mag));
      Eigen::Matrix3d H;
      ASSERT_EQ(estimate_homography(s.goal, s.current, HomographyMethod::kLinear, &H),
                HomographyStatus::kOk);
      HomographyDecomposition dec;
      ASSERT_TRUE(decompose_homography(H, Eigen::Vector3d::UnitZ(), &dec)) << what;
      // Pure rotations (tasks 1 and 3) have t = 0: one solution, H = R.
      const bool rot = tc.kind == TaskKind::kOpticalAxisRotation || tc.kind == TaskKind::kCameraYRotation;
      EXPECT_EQ(dec.pure_rotation, rot) << what;
      EXPECT_EQ(dec.count, rot ? 1 : 4) << what;
      // Every solution reproduces H exactly (eq. 2).
      for (int k = 0; k < dec.count; ++k) {
        const PlanarMotion& m = dec.solutions[k];
        const Eigen::Matrix3d Hk =
            m.R * (Eigen::Matrix3d::Identity() - m.t_over_d * m.n.transpose());
        EXPECT_LT((Hk - H).cwiseAbs().maxCoeff(), 1e-9) << what << " solution " << k;
        EXPECT_NEAR(m.R.determinant(), 1.0, 1e-12);
        EXPECT_TRUE((m.R.transpose() * m.R).isIdentity(1e-12));
      }
      // The selection rule of the first iteration picks the true one.
      const int k = select_solution(dec, s.goal, s.current, Eigen::Vector3d::UnitZ());
      ASSERT_GE(k, 0) << what;
      expect_motion_near(dec.solutions[k], s, 1e-8, what);
    }
}

TEST(HomographyDecompose, VisibilityLeavesTwoOfFourAndTheTruthIsOneOfThem) {
  // A general motion and a tilted plane: build the scene directly (not via Target), so the
  // normal is not the optical axis and the first-iteration rule matters.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int tried = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d n = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 1).normalized();
    const double d = 1.4;
    const Eigen::Matrix3d Rc = rotation(Eigen::Vector3d(u(rng), u(rng), u(rng)), 0.5 * u(rng));
    const Eigen::Vector3d tc(0.3 * u(rng), 0.3 * u(rng), 0.4 * u(rng));
    // Four points on the plane n^T X = d around the optical axis.
    const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1), c = d / n.z() * Eigen::Vector3d::UnitZ();
    Points3 P;
    P.col(0) = c - 0.1 * e1 - 0.1 * e2;
    P.col(1) = c + 0.1 * e1 - 0.1 * e2;
    P.col(2) = c + 0.1 * e1 + 0.1 * e2;
    P.col(3) = c - 0.1 * e1 + 0.1 * e2;
    const Points3 Pc = points_in_camera(P, Pose{Rc, tc});
    if ((Pc.row(2).array() <= 0.2).any()) continue;
    ++tried;
    Xy g, cur;
    for (int i = 0; i < kNumPoints; ++i) {
      g.col(i) = P.col(i).hnormalized();
      cur.col(i) = Pc.col(i).hnormalized();
    }
    Eigen::Matrix3d H;
    ASSERT_EQ(estimate_homography(g, cur, HomographyMethod::kLinear, &H), HomographyStatus::kOk);
    HomographyDecomposition dec;
    ASSERT_TRUE(decompose_homography(H, n, &dec));
    ASSERT_EQ(dec.count, 4);
    int visible = 0, truth = -1;
    for (int k = 0; k < 4; ++k) {
      const PlanarMotion& m = dec.solutions[k];
      bool vis = true;
      for (int i = 0; i < kNumPoints; ++i) vis = vis && m.n.dot(g.col(i).homogeneous()) > 0;
      visible += vis;
      if ((m.R - Rc.transpose()).norm() < 1e-8 && (m.t_over_d - tc / d).norm() < 1e-8 &&
          (m.n - n).norm() < 1e-8)
        truth = k;
    }
    // Of each pair {R, T, N}, {R, -T, -N} exactly one has n^T m* > 0; requiring it for all
    // four points can also remove the second pair's survivor.
    EXPECT_GE(visible, 1) << trial;
    EXPECT_LE(visible, 2) << trial;
    ASSERT_GE(truth, 0) << trial;
    // Given the true normal as the reference (option goal_normal, or the previous
    // iteration's normal), the rule selects the truth.
    EXPECT_EQ(select_solution(dec, g, cur, n), truth) << trial;
  }
  EXPECT_GT(tried, 30);
}

TEST(HomographyDecompose, TrackerFollowsThePreviousNormal) {
  // Along a path of poses the tracker keeps choosing the true solution from the previous
  // normal, and reset() returns it to the first-iteration rule.
  HomographyTracker tr(HomographyMethod::kLinear, FirstNormal::kGoalAxis);
  tr.reset(Eigen::Vector3d::UnitZ());
  for (double mag = 60; mag >= 5; mag -= 5) {
    const Scene s = make_scene(task_pose(TaskKind::kFeatureRotation, mag));
    Eigen::Matrix3d H;
    PlanarMotion m;
    ASSERT_EQ(tr.update(s.goal, s.current, &H, &m), HomographyStatus::kOk);
    expect_motion_near(m, s, 1e-8, std::to_string(mag));
    EXPECT_LT((tr.previous_normal() - s.n_true).norm(), 1e-8);
  }
  HomographyTracker bad(HomographyMethod::kLinear, FirstNormal::kGoalNormal);
  const Eigen::Vector3d tilted = Eigen::Vector3d(0.2, 0, 1).normalized();
  bad.reset(tilted);
  EXPECT_LT((bad.previous_normal() - tilted).norm(), 1e-15);
}

// A planar target with 8 points (square corners and edge midpoints), to show what refinement
// does when the system is over-determined.
Eigen::Matrix<double, 3, 8> eight_points() {
  Eigen::Matrix<double, 3, 8> P;
  const double h = 0.1, z = 1.4;
  P << -h, 0, h, h, h, 0, -h, -h,
       -h, -h, -h, 0, h, h, h, 0,
        z, z, z, z, z, z, z, z;
  return P;
}

TEST(HomographyRefine, FourPointsAreAMinimalProblemSoRefinementCannotImprove) {
  // With 4 points the DLT interpolates the noisy points exactly: its symmetric transfer error
  // is round-off, and refinement (whose cost that error is) has nothing left to remove.
  const Intrinsics K;
  PixelNoise noise(0.5, 11);
  for (int trial = 0; trial < 50; ++trial) {
    const Scene s = make_scene(task_pose(TaskKind::kFeatureRotation, 40));
    Features px;
    for (int i = 0; i < kNumPoints; ++i) px.col(i) = K.denormalize(s.current.col(i));
    noise.apply(px);
    Xy c;
    for (int i = 0; i < kNumPoints; ++i) c.col(i) = K.normalize(px.col(i));
    Eigen::Matrix3d Hl, Hr;
    ASSERT_EQ(estimate_homography(s.goal, c, HomographyMethod::kLinear, &Hl), HomographyStatus::kOk);
    ASSERT_EQ(estimate_homography(s.goal, c, HomographyMethod::kRefined, &Hr), HomographyStatus::kOk);
    EXPECT_LT(symmetric_transfer_error(Hl, s.goal, c) * K.focal_px, 1e-7);
    EXPECT_LT(symmetric_transfer_error(Hr, s.goal, c) * K.focal_px, 1e-7);
    EXPECT_LT((Hl - Hr).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(HomographyRefine, LowersMeanSymmetricTransferErrorOnOverdeterminedNoisyPoints) {
  const Intrinsics K;
  const Eigen::Matrix<double, 3, 8> P = eight_points();
  const int trials = 400;
  double sum_lin = 0, sum_ref = 0, sum_d2 = 0;
  int better = 0, worse = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose T = task_pose(TaskKind::kFeatureRotation, 20 + (trial % 5) * 10);
    Eigen::Matrix<double, 2, 8> g, c;
    PixelNoise noise(0.8, 1000 + trial);
    for (int i = 0; i < 8; ++i) {
      g.col(i) = K.normalize(K.project(P.col(i)));
      const Eigen::Vector3d pc = T.R.transpose() * (P.col(i) - T.t);
      Features one = Features::Zero();
      one.col(0) = K.project(pc);
      noise.apply(one);  // draws for 4 points; we use the first
      c.col(i) = K.normalize(one.col(0));
    }
    Eigen::Matrix3d Hl, Hr;
    ASSERT_EQ(estimate_homography(g, c, HomographyMethod::kLinear, &Hl), HomographyStatus::kOk);
    ASSERT_EQ(estimate_homography(g, c, HomographyMethod::kRefined, &Hr), HomographyStatus::kOk);
    const double el = symmetric_transfer_error(Hl, g, c) * K.focal_px;
    const double er = symmetric_transfer_error(Hr, g, c) * K.focal_px;
    sum_lin += el;
    sum_ref += er;
    sum_d2 += (el - er) * (el - er);
    better += er < el - 1e-12;
    worse += er > el + 1e-12;
  }
  const double mean_lin = sum_lin / trials, mean_ref = sum_ref / trials;
  const double mean_gain = mean_lin - mean_ref;
  const double sd = std::sqrt(std::max(0.0, sum_d2 / trials - mean_gain * mean_gain));
  const double stderr_gain = sd / std::sqrt(static_cast<double>(trials));
  RecordProperty("mean_transfer_linear_px", std::to_string(mean_lin));
  RecordProperty("mean_transfer_refined_px", std::to_string(mean_ref));
  std::printf("8 points, sigma 0.8 px, %d trials: RMS symmetric transfer error linear %.4f px, "
              "refined %.4f px (paired gain %.5f +- %.5f px), refined better in %d, worse in %d\n",
              trials, mean_lin, mean_ref, mean_gain, stderr_gain, better, worse);
  // Paired test on common noise: the mean gain is positive beyond 5 standard errors.
  EXPECT_GT(mean_gain, 5 * stderr_gain);
  // LM starts from the DLT and keeps a step only if it lowers the cost: never worse.
  EXPECT_EQ(worse, 0);
}

// A 4 x 4 grid on the paper's 0.2 m square, 1.4 m in front of the goal camera.
Eigen::Matrix<double, 3, 16> sixteen_points() {
  Eigen::Matrix<double, 3, 16> P;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) P.col(4 * r + c) = Eigen::Vector3d(-0.1 + c / 15.0, -0.1 + r / 15.0, 1.4);
  return P;
}

// Goal image exact, current image of the camera at T with Gaussian pixel noise (seeded), both
// in normalized coordinates; `exact` is the noise-free current image.
template <int N>
void images(const Eigen::Matrix<double, 3, N>& P, const Pose& T, double sigma_px, int seed,
            Eigen::Matrix<double, 2, N>* g, Eigen::Matrix<double, 2, N>* c,
            Eigen::Matrix<double, 2, N>* exact) {
  const Intrinsics K;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_px);
  for (int i = 0; i < N; ++i) {
    g->col(i) = K.normalize(K.project(P.col(i)));
    const Eigen::Vector2d px = K.project(T.R.transpose() * (P.col(i) - T.t));
    exact->col(i) = K.normalize(px);
    const Eigen::Vector2d noisy = px + Eigen::Vector2d(noise(rng), noise(rng));
    c->col(i) = K.normalize(noisy);
  }
}

TEST(HomographyRefineTransfer, RecoversTheTrueHomographyFromExactPoints) {
  const Eigen::Matrix<double, 3, 16> P = sixteen_points();
  for (double deg : {10.0, 40.0, 70.0}) {
    const Pose T = task_pose(TaskKind::kFeatureRotation, deg);
    Eigen::Matrix<double, 2, 16> g, c, exact;
    images<16>(P, T, 0.0, 1, &g, &c, &exact);
    Eigen::Matrix3d Hl, Ht;
    ASSERT_EQ(estimate_homography(g, c, HomographyMethod::kLinear, &Hl), HomographyStatus::kOk);
    ASSERT_EQ(estimate_homography(g, c, HomographyMethod::kRefinedTransfer, &Ht),
              HomographyStatus::kOk);
    // Both Euclidean-normalized (estimate.h): the same matrix, not only up to scale.
    EXPECT_LT((Hl - Ht).cwiseAbs().maxCoeff(), 1e-10) << deg;
    EXPECT_LT(transfer_error(Ht, g, exact) * Intrinsics().focal_px, 1e-9) << deg;
  }
}

// With the goal image exact and Gaussian noise in the current image only, the transfer error
// in the current image is the maximum-likelihood cost (Hartley & Zisserman, eq. 4.6). Its
// minimizer must (a) never have a higher cost than the DLT it starts from, (b) put the exact
// goal points closer to the exact current points than the symmetric refinement does, whose
// backward half fits the exact goal points to the current image's noise (paired on the same
// noise, beyond 5 standard errors), and (c) stay within 1 % of the Hartley-normalized DLT,
// which at these noise levels is already close to the maximum-likelihood estimate (measured:
// 0.09 % apart, about two standard errors, so no ordering between the two is asserted;
// docs/CONTROLLERS.md, the homography study, has the per-sigma numbers).
TEST(HomographyRefineTransfer, IsCloserToTheTruthThanTheSymmetricRefinementOnSixteenNoisyPoints) {
  const Eigen::Matrix<double, 3, 16> P = sixteen_points();
  const double f = Intrinsics().focal_px;
  const int trials = 2000;
  double sum_gain = 0, sum_gain2 = 0, sum_lin = 0, sum_ml = 0, sum_sym = 0;
  int worse_cost = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose T = task_pose(TaskKind::kFeatureRotation, 10 + (trial % 7) * 10);
    Eigen::Matrix<double, 2, 16> g, c, exact;
    images<16>(P, T, 0.8, 5000 + trial, &g, &c, &exact);
    Eigen::Matrix3d Hl, Ht, Hs;
    ASSERT_EQ(estimate_homography(g, c, HomographyMethod::kLinear, &Hl), HomographyStatus::kOk);
    ASSERT_EQ(estimate_homography(g, c, HomographyMethod::kRefinedTransfer, &Ht),
              HomographyStatus::kOk);
    ASSERT_EQ(estimate_homography(g, c, HomographyMethod::kRefined, &Hs), HomographyStatus::kOk);
    worse_cost += transfer_error(Ht, g, c) > transfer_error(Hl, g, c) + 1e-15;
    const double el = transfer_error(Hl, g, exact) * f, et = transfer_error(Ht, g, exact) * f;
    const double es = transfer_error(Hs, g, exact) * f;
    sum_lin += el;
    sum_ml += et;
    sum_sym += es;
    sum_gain += es - et;
    sum_gain2 += (es - et) * (es - et);
  }
  const double gain = sum_gain / trials;
  const double se = std::sqrt(std::max(0.0, sum_gain2 / trials - gain * gain) / trials);
  std::printf("16 points, sigma 0.8 px, %d trials: RMS distance of H f* to the exact points: "
              "linear %.4f px, refined_transfer %.4f px, refined %.4f px (paired gain of "
              "refined_transfer over refined %.5f +- %.5f px)\n",
              trials, sum_lin / trials, sum_ml / trials, sum_sym / trials, gain, se);
  EXPECT_EQ(worse_cost, 0);
  EXPECT_GT(gain, 5 * se);
  EXPECT_LT(std::abs(sum_ml - sum_lin), 0.01 * sum_lin);
}

TEST(HomographyStudy, RowsAndZeroNoiseExactness) {
  HomographyStudyConfig cfg;
  for (const TaskCase& tc : all_tasks())
    cfg.poses.push_back({task_name(tc.kind), tc.magnitudes[1], task_pose(tc.kind, tc.magnitudes[1])});
  cfg.sigmas_px = {0.0, 0.5};
  cfg.trials = 3;
  const std::vector<HomographyStudyRow> rows = run_homography_study(cfg);
  ASSERT_EQ(rows.size(), cfg.poses.size() * 2 * 3 * homography_methods().size());
  for (const HomographyStudyRow& r : rows) {
    ASSERT_FALSE(r.failed) << r.task << " " << r.magnitude;
    if (r.sigma_px == 0) {
      // OpenCV works in 32-bit floats (see AllMethodsExactWithoutNoise).
      const double f = r.method == HomographyMethod::kOpenCV ? 1e3 : 1.0;
      EXPECT_LT(r.rotation_error_deg, 1e-6 * f) << homography_method_name(r.method) << r.task;
      EXPECT_LT(r.translation_error, 1e-9 * f) << homography_method_name(r.method) << r.task;
      // Tasks 1 and 3 are pure rotations: the normal is unobservable (NaN in the rows).
      if (r.task == "optical_axis_rotation" || r.task == "camera_y_rotation")
        EXPECT_TRUE(std::isnan(r.normal_error_deg));
      else
        EXPECT_LT(r.normal_error_deg, 1e-6 * f) << homography_method_name(r.method) << r.task;
      EXPECT_LT(r.true_transfer_error_px, 1e-6 * f) << homography_method_name(r.method) << r.task;
    } else {
      EXPECT_GT(r.true_transfer_error_px, 0);
    }
  }
  // Common random numbers: the methods of one (pose, sigma, trial) saw the same noise, so
  // linear and both refinements (all exact interpolants of 4 points) agree to round-off.
  const size_t m = homography_methods().size();
  for (size_t i = 0; i + m - 1 < rows.size(); i += m) {
    ASSERT_EQ(rows[i].method, HomographyMethod::kLinear);
    ASSERT_EQ(rows[i + 1].method, HomographyMethod::kRefined);
    ASSERT_EQ(rows[i + 2].method, HomographyMethod::kRefinedTransfer);
    EXPECT_NEAR(rows[i].rotation_error_deg, rows[i + 1].rotation_error_deg, 1e-6);
    EXPECT_NEAR(rows[i].rotation_error_deg, rows[i + 2].rotation_error_deg, 1e-6);
  }
  // The same configuration gives the same rows (but time).
  const std::vector<HomographyStudyRow> again = run_homography_study(cfg);
  for (size_t i = 0; i < rows.size(); ++i)
    EXPECT_EQ(rows[i].rotation_error_deg, again[i].rotation_error_deg);
}

}  // namespace
}  // namespace vs
