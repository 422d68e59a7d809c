// The closed-form solver (homography_solver: closed_form) against the reference (the DLT and the
// 3x3 SVD), which stays the judge: on random homographies of a plane seen from random poses, on
// near-repeated singular values (motion along the normal: sigma_1 = sigma_2 or sigma_2 =
// sigma_3 exactly at zero perturbation), on near-rotations, and on degenerate point sets.
//
// Bounds. Both solvers compute the same exact quantities from the same inputs, so they differ
// by round-off amplified by the conditioning: the 4-point map by the condition of the
// normalized point sets (well below 1e3 for the poses here), the eigenvectors of H^T H by
// 1 / (relative eigenvalue gap), which the closed form keeps above kClosedFormTie = 1e-4 by
// deferring to the SVD. With eps = 2.2e-16 that gives ~1e-13 for H and ~1e-12 for the motion;
// the bounds below (1e-11 for H, 1e-9 for R, t/d and n) leave that margin and are still far
// below what a pixel of noise changes (~1e-3).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "homography/decompose.h"
#include "homography/estimate.h"
#include "homography/tracker.h"

namespace vs {
namespace {

using Xy = Eigen::Matrix<double, 2, 4>;
constexpr double kHBound = 1e-11;       // relative Frobenius difference of H
constexpr double kMotionBound = 1e-9;   // |R - R'|_F, |t/d - t'/d| / max(1, |t/d|), |n - n'|

struct Plane {
  Xy goal, current;
  Eigen::Matrix3d R;  // R_cur_goal
  Eigen::Vector3d t;  // camera centre in the goal frame / d
  Eigen::Vector3d n;
};

Eigen::Matrix3d random_rotation(std::mt19937_64& rng, double max_angle) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Vector3d axis(u(rng), u(rng), u(rng));
  if (axis.norm() < 1e-3) axis = Eigen::Vector3d::UnitZ();
  return Eigen::AngleAxisd(max_angle * u(rng), axis.normalized()).toRotationMatrix();
}

// Four points on the plane n^T X* = 1 (d = 1) around the goal optical axis, seen from the goal
// and from the current camera X = R (X* - t).
bool make_plane(std::mt19937_64& rng, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                const Eigen::Vector3d& n, Plane* p) {
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  p->R = R;
  p->t = t;
  p->n = n;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d m(0.1 * corners[i][0] + 0.02 * u(rng), 0.1 * corners[i][1] + 0.02 * u(rng), 1);
    const Eigen::Vector3d X = m / n.dot(m);  // on the plane
    const Eigen::Vector3d Xc = R * (X - t);
    if (X.z() <= 0.1 || Xc.z() <= 0.1) return false;
    p->goal.col(i) = X.hnormalized();
    p->current.col(i) = Xc.hnormalized();
  }
  return true;
}

Eigen::Vector3d random_normal(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  return Eigen::Vector3d(u(rng), u(rng), 1).normalized();
}

double rel(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return (a - b).norm() / b.norm(); }

// The largest difference between a solution of `fast` and its closest solution of `ref`;
// +inf when the counts differ.
double motion_difference(const HomographyDecomposition& fast, const HomographyDecomposition& ref) {
  if (fast.count != ref.count || fast.pure_rotation != ref.pure_rotation)
    return std::numeric_limits<double>::infinity();
  double worst = 0;
  for (int i = 0; i < fast.count; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < ref.count; ++j) {
      const PlanarMotion &a = fast.solutions[i], &b = ref.solutions[j];
      const double d = std::max({(a.R - b.R).norm(),
                                 (a.t_over_d - b.t_over_d).norm() / std::max(1.0, b.t_over_d.norm()),
                                 (a.n - b.n).norm()});
      best = std::min(best, d);
    }
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(HomographyClosedForm, SolverNamesRoundTrip) {
  for (HomographySolver s : {HomographySolver::kReference, HomographySolver::kClosedForm}) {
    HomographySolver back;
    ASSERT_TRUE(parse_homography_solver(homography_solver_name(s), &back));
    EXPECT_EQ(back, s);
  }
  HomographySolver out;
  EXPECT_FALSE(parse_homography_solver("fast", &out));
}

TEST(HomographyClosedForm, FourPointMapMatchesTheDltAndTheTruthOnRandomPlanes) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int n_cases = 0;
  double worst_ref = 0, worst_truth = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Plane p;
    if (!make_plane(rng, random_rotation(rng, 1.2), Eigen::Vector3d(u(rng), u(rng), u(rng)),
                    random_normal(rng), &p))
      continue;
    for (HomographyMethod m : {HomographyMethod::kLinear, HomographyMethod::kRefined}) {
      Eigen::Matrix3d Hr, Hf;
      ASSERT_EQ(estimate_homography(p.goal, p.current, m, &Hr, HomographySolver::kReference),
                HomographyStatus::kOk);
      ASSERT_EQ(estimate_homography(p.goal, p.current, m, &Hf, HomographySolver::kClosedForm),
                HomographyStatus::kOk);
      const Eigen::Matrix3d H_true =
          p.R * (Eigen::Matrix3d::Identity() - p.t * p.n.transpose());
      worst_ref = std::max(worst_ref, rel(Hf, Hr));
      worst_truth = std::max(worst_truth, rel(Hf, H_true));
      ++n_cases;
    }
  }
  ASSERT_GT(n_cases, 4000);
  EXPECT_LT(worst_ref, kHBound);
  EXPECT_LT(worst_truth, kHBound);
}

TEST(HomographyClosedForm, NoisyPointsStillInterpolatedExactly) {
  // With noise the four points are no longer the image of a plane under the true pose, but
  // four points always have an exact homography: both solvers interpolate them.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 1e-3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 500; ++trial) {
    Plane p;
    if (!make_plane(rng, random_rotation(rng, 0.8), Eigen::Vector3d(u(rng), u(rng), u(rng)),
                    random_normal(rng), &p))
      continue;
    for (int i = 0; i < 4; ++i) p.current.col(i) += Eigen::Vector2d(noise(rng), noise(rng));
    Eigen::Matrix3d Hr, Hf;
    ASSERT_EQ(estimate_homography(p.goal, p.current, HomographyMethod::kLinear, &Hr),
              HomographyStatus::kOk);
    ASSERT_EQ(estimate_homography(p.goal, p.current, HomographyMethod::kLinear, &Hf,
                                  HomographySolver::kClosedForm),
              HomographyStatus::kOk);
    EXPECT_LT(rel(Hf, Hr), kHBound);
    EXPECT_LT(symmetric_transfer_error(Hf, p.goal, p.current), 1e-13);
  }
}

TEST(HomographyClosedForm, DegeneratePointSetsRefusedLikeTheReference) {
  Xy good;
  good << -0.1, 0.1, 0.1, -0.1, -0.1, -0.1, 0.1, 0.1;
  const Xy cur = good * 1.1;
  Xy collinear = good;
  collinear.col(2) = 0.5 * (good.col(0) + good.col(1));  // three points on one line
  Xy coincident = good;
  coincident.col(3) = good.col(0);
  Xy nan = good;
  nan(0, 0) = std::nan("");
  for (const Xy* bad : {&collinear, &coincident, &nan}) {
    for (HomographySolver s : {HomographySolver::kReference, HomographySolver::kClosedForm}) {
      Eigen::Matrix3d H;
      EXPECT_EQ(estimate_homography(*bad, cur, HomographyMethod::kLinear, &H, s),
                HomographyStatus::kDegenerate);
      EXPECT_EQ(estimate_homography(good, *bad, HomographyMethod::kLinear, &H, s),
                HomographyStatus::kDegenerate);
    }
  }
  // N != 4: the closed form does not apply; the result is the reference's, bit for bit.
  Eigen::Matrix<double, 2, 5> g5, c5;
  g5 << good, Eigen::Vector2d(0.03, 0.01);
  c5 << cur, Eigen::Vector2d(0.033, 0.011);
  Eigen::Matrix3d Hr, Hf;
  ASSERT_EQ(estimate_homography(g5, c5, HomographyMethod::kLinear, &Hr), HomographyStatus::kOk);
  ASSERT_EQ(estimate_homography(g5, c5, HomographyMethod::kLinear, &Hf,
                                HomographySolver::kClosedForm),
            HomographyStatus::kOk);
  EXPECT_EQ(Hf, Hr);
}

// H = R (I - t n^T) scaled as estimate_homography returns it (middle singular value 1).
Eigen::Matrix3d euclidean(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const Eigen::Vector3d& n) {
  const Eigen::Matrix3d H = R * (Eigen::Matrix3d::Identity() - t * n.transpose());
  Xy goal;
  goal << -0.1, 0.1, 0.1, -0.1, -0.1, -0.1, 0.1, 0.1;
  Eigen::Matrix3d He = H;
  EXPECT_TRUE(normalize_euclidean(goal, &He));
  return He;
}

void expect_decompositions_agree(const Eigen::Matrix3d& H, double* worst, int* fallbacks) {
  const Eigen::Vector3d n_prev = Eigen::Vector3d::UnitZ();
  HomographyDecomposition ref, fast;
  ASSERT_TRUE(decompose_homography(H, n_prev, &ref, HomographySolver::kReference));
  ASSERT_TRUE(decompose_homography(H, n_prev, &fast, HomographySolver::kClosedForm));
  const double d = motion_difference(fast, ref);
  ASSERT_LT(d, kMotionBound) << "H =\n" << H;
  *worst = std::max(*worst, d);
  // A fallback gives the reference bit for bit.
  bool same = fast.count == ref.count;
  for (int k = 0; same && k < ref.count; ++k)
    same = fast.solutions[k].R == ref.solutions[k].R &&
           fast.solutions[k].t_over_d == ref.solutions[k].t_over_d &&
           fast.solutions[k].n == ref.solutions[k].n;
  *fallbacks += same;
}

TEST(HomographyClosedForm, DecompositionMatchesTheSvdOnRandomHomographies) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  double worst = 0;
  int fallbacks = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const Eigen::Vector3d t(u(rng), u(rng), u(rng));
    expect_decompositions_agree(euclidean(random_rotation(rng, 1.5), t, random_normal(rng)), &worst,
                                &fallbacks);
  }
  EXPECT_LT(worst, kMotionBound);
  EXPECT_LT(fallbacks, 50);  // random motions rarely have near-repeated singular values
}

TEST(HomographyClosedForm, NearRepeatedSingularValuesAndNearRotations) {
  // t along the normal (task 2: advance or retreat along the optical axis) makes sigma_1 =
  // sigma_2 or sigma_2 = sigma_3 exactly; perturbations from 1e-13 to 1e-1 sweep the gap
  // through the fallback threshold. Tiny t approaches a pure rotation.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  int fallbacks = 0, cases = 0;
  for (double along : {-0.5, -0.1, 0.1, 0.4}) {
    for (double eps = 1e-13; eps < 0.2; eps *= 10) {
      for (int trial = 0; trial < 20; ++trial) {
        const Eigen::Vector3d n = random_normal(rng);
        const Eigen::Vector3d t = along * n + eps * Eigen::Vector3d(u(rng), u(rng), u(rng));
        expect_decompositions_agree(euclidean(random_rotation(rng, 1.0), t, n), &worst, &fallbacks);
        ++cases;
      }
    }
  }
  for (double eps = 1e-13; eps < 0.2; eps *= 10) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector3d t = eps * Eigen::Vector3d(u(rng), u(rng), u(rng));
      expect_decompositions_agree(euclidean(random_rotation(rng, 1.0), t, random_normal(rng)),
                                  &worst, &fallbacks);
      ++cases;
    }
  }
  EXPECT_LT(worst, kMotionBound);
  // Both branches are exercised: the fallback near the ties, the closed form away from them.
  EXPECT_GT(fallbacks, cases / 4);
  EXPECT_LT(fallbacks, cases);
}

TEST(HomographyClosedForm, TrackerSelectsTheSameMotion) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  HomographyTracker ref(HomographyMethod::kLinear, FirstNormal::kGoalAxis),
      fast(HomographyMethod::kLinear, FirstNormal::kGoalAxis, HomographySolver::kClosedForm);
  int n_cases = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Plane p;
    if (!make_plane(rng, random_rotation(rng, 0.8), Eigen::Vector3d(u(rng), u(rng), u(rng)),
                    random_normal(rng), &p))
      continue;
    ref.reset(p.n);
    fast.reset(p.n);
    Eigen::Matrix3d Hr, Hf;
    PlanarMotion mr, mf;
    const HomographyStatus sr = ref.update(p.goal, p.current, &Hr, &mr);
    ASSERT_EQ(fast.update(p.goal, p.current, &Hf, &mf), sr);
    if (sr != HomographyStatus::kOk) continue;
    EXPECT_LT((mf.R - mr.R).norm(), kMotionBound);
    EXPECT_LT((mf.t_over_d - mr.t_over_d).norm(), kMotionBound * std::max(1.0, mr.t_over_d.norm()));
    EXPECT_LT((mf.n - mr.n).norm(), kMotionBound);
    // The visible pair can leave the choice ambiguous; where the reference found the true
    // motion, the closed form did too.
    if ((mr.R - p.R).norm() < 1e-8) {
      EXPECT_LT((mf.R - p.R).norm(), 1e-8);
    }
    ++n_cases;
  }
  EXPECT_GT(n_cases, 500);
}

}  // namespace
}  // namespace vs
