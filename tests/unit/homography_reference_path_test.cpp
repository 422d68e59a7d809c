// The default (reference) homography path takes shortcuts that must give the same bits as the
// plain computation: every paper spec's episodes.csv depends on them
// (tests/specs/results_unchanged.sh). Each shortcut is held here against the plain computation,
// compared bit for bit (not to a tolerance) on random, noisy and degenerate inputs:
//  - the decomposition's SVD without U (JacobiSVD's V and singular values do not depend on U);
//  - the 8x8 system's condition branch decided by a bound before Eigen's estimate;
//  - the goal image's normalization prepared once per goal (HomographyGoal);
//  - the whole 4-point estimate against the plain computation written out here.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "homography/decompose.h"
#include "homography/estimate.h"
#include "homography/tracker.h"

namespace vs {
namespace {

using Xy = Eigen::Matrix<double, 2, 4>;
using Matrix8 = Eigen::Matrix<double, 8, 8>;
using Vector8 = Eigen::Matrix<double, 8, 1>;

template <class A, class B>
bool same_bits(const A& a, const B& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (int j = 0; j < a.cols(); ++j)
    for (int i = 0; i < a.rows(); ++i) {
      const double x = a(i, j), y = b(i, j);
      if (std::memcmp(&x, &y, sizeof x) != 0) return false;
    }
  return true;
}

Eigen::Matrix3d random_rotation(std::mt19937_64& rng, double max_angle) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Vector3d axis(u(rng), u(rng), u(rng));
  if (axis.norm() < 1e-3) axis = Eigen::Vector3d::UnitZ();
  return Eigen::AngleAxisd(max_angle * u(rng), axis.normalized()).toRotationMatrix();
}

// 3x3 matrices of every kind the decomposition meets and some it should not: random entries,
// Euclidean homographies R (I - t n^T), pure rotations, motions along the normal (singular
// values repeated exactly at zero perturbation, as on task 2), rank-deficient and zero
// matrices, exact diagonal ties, and scales far from 1.
std::vector<Eigen::Matrix3d> test_matrices() {
  std::mt19937_64 rng(2003);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Matrix3d> out;
  for (int k = 0; k < 3000; ++k) out.push_back(Eigen::Matrix3d::Random());
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Matrix3d R = random_rotation(rng, 3.0);
    const Eigen::Vector3d n = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 1).normalized();
    const Eigen::Vector3d t(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
    out.push_back(R * (Eigen::Matrix3d::Identity() - t * n.transpose()));
    out.push_back(R);
    out.push_back(R * (Eigen::Matrix3d::Identity() - (0.5 * u(rng)) * n * n.transpose()));
    const double eps = std::pow(10.0, -15 + 14 * (0.5 + 0.5 * u(rng)));
    out.push_back(R * (Eigen::Matrix3d::Identity() - (0.3 * u(rng)) * n * n.transpose() +
                       eps * Eigen::Matrix3d::Random()));
    out.push_back(R * Eigen::Vector3d(1, 1, 1 + eps).asDiagonal() * R.transpose());
  }
  for (double s : {1e-12, 1e-3, 1.0, 1e3, 1e12}) {
    out.push_back(s * Eigen::Matrix3d::Identity());
    out.push_back(s * Eigen::Vector3d(1, 1, 0).asDiagonal().toDenseMatrix());
    out.push_back(s * Eigen::Vector3d(2, 1, 1).asDiagonal().toDenseMatrix());
    out.push_back(s * Eigen::Vector3d(1, 2, 2).asDiagonal().toDenseMatrix());
    Eigen::Matrix3d P;
    P << 0, 1, 0, 0, 0, 1, 1, 0, 0;
    out.push_back(s * P);
    out.push_back(s * Eigen::Vector3d(1, 2, 3) * Eigen::RowVector3d(-1, 0.5, 2));  // rank 1
  }
  out.push_back(Eigen::Matrix3d::Zero());
  return out;
}

TEST(HomographyReferencePath, JacobiSvdWithoutUGivesTheSameSingularValuesAndV) {
  int n = 0;
  for (const Eigen::Matrix3d& H : test_matrices()) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> uv(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::JacobiSVD<Eigen::Matrix3d> v(H, Eigen::ComputeFullV);
    ASSERT_TRUE(same_bits(uv.singularValues(), v.singularValues())) << "H =\n" << H;
    ASSERT_TRUE(same_bits(uv.matrixV(), v.matrixV())) << "H =\n" << H;
    ++n;
  }
  EXPECT_GT(n, 15000);
}

// The 8x8 system of the 4-point DLT as four_point_system builds it, from normalized points.
void dlt_system(const Eigen::Matrix<double, 3, 4>& g, const Eigen::Matrix<double, 3, 4>& c,
                Matrix8* A8, Vector8* b8) {
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d gi = g.col(i), ci = c.col(i);
    Eigen::Matrix<double, 9, 1> r1, r2;
    r1 << 0, 0, 0, -gi, ci.y() * gi;
    r2 << gi, 0, 0, 0, -ci.x() * gi;
    A8->row(2 * i) = r1.head<8>().transpose();
    A8->row(2 * i + 1) = r2.head<8>().transpose();
    (*b8)(2 * i) = -r1(8);
    (*b8)(2 * i + 1) = -r2(8);
  }
}

double l1_norm(const Matrix8& A) { return A.cwiseAbs().colwise().sum().maxCoeff(); }

TEST(HomographyReferencePath, RcondBoundNeverContradictsTheEstimate) {
  // Wherever the bound answers, Eigen's estimate must say the same; over-the-threshold and
  // far-under matrices, singular values spread over up to 20 decades, singular ones.
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  int decided = 0, decided_ill = 0, n_ill = 0;
  for (int k = 0; k < 20000; ++k) {
    const double decades = 20.0 * (k % 100) / 99.0;
    const Matrix8 Q1 = Eigen::HouseholderQR<Matrix8>(Matrix8::Random()).householderQ();
    const Matrix8 Q2 = Eigen::HouseholderQR<Matrix8>(Matrix8::Random()).householderQ();
    Vector8 s;
    for (int i = 0; i < 8; ++i) s(i) = std::pow(10.0, -decades * (0.5 + 0.5 * u(rng)));
    s(0) = 1;
    Matrix8 A = std::pow(10.0, 3 * u(rng)) * Q1 * s.asDiagonal() * Q2.transpose();
    if (k % 7 == 0) A.col(k % 8).setZero();  // singular
    if (k % 11 == 0) A.row(k % 8) = A.row((k + 3) % 8);
    const Eigen::PartialPivLU<Matrix8> lu(A);
    const bool estimate = lu.rcond() > 1e-10;
    if (!estimate) ++n_ill;
    if (rcond_certainly_above(lu, l1_norm(A), 1e-10)) {
      ++decided;
      ASSERT_TRUE(estimate) << "A =\n" << A;
      if (s.minCoeff() < 1e-6) ++decided_ill;
    }
  }
  EXPECT_GT(n_ill, 3000);  // the estimate's other answer is exercised
  EXPECT_GT(decided, 3000);
  EXPECT_GT(decided_ill, 100);  // the bound is not only for the trivially well-conditioned
}

TEST(HomographyReferencePath, RcondBoundDecidesTheDltSystemsOfThePaperTarget) {
  // The bound is useful only if it answers on the systems the 4-point DLT builds: the square
  // target from random poses, with and without noise.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 1e-3);
  int n = 0, decided = 0;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Matrix3d R = random_rotation(rng, 1.5);
    const Eigen::Vector3d t(0.3 * u(rng), 0.3 * u(rng), 0.6 * u(rng));
    Xy goal, cur;
    bool ok = true;
    const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d X(0.01 * corners[i][0], 0.01 * corners[i][1], 0.6);
      const Eigen::Vector3d Xc = R * (X - t);
      ok = ok && Xc.z() > 0.05;
      goal.col(i) = X.hnormalized();
      cur.col(i) = Xc.hnormalized() + Eigen::Vector2d(noise(rng), noise(rng)) * (k % 2);
    }
    if (!ok) continue;
    const HomographyGoal g = prepare_homography_goal(goal), c = prepare_homography_goal(cur);
    if (!g.usable || !c.usable) continue;
    Matrix8 A8;
    Vector8 b8;
    dlt_system(g.normalized4, c.normalized4, &A8, &b8);
    const Eigen::PartialPivLU<Matrix8> lu(A8);
    ++n;
    if (rcond_certainly_above(lu, l1_norm(A8), 1e-10)) {
      ++decided;
      ASSERT_TRUE(lu.rcond() > 1e-10);
    }
  }
  ASSERT_GT(n, 3000);
  EXPECT_GT(decided, 0.999 * n);
}

TEST(HomographyReferencePath, LuSolveAsBlockedIsEigensSolveIntoARunTimeSizedBlock) {
#if defined(__clang__)
  // The operation order reproduced is that of Eigen's blocked solver as GCC compiles it for the
  // project's Release build (the results digest's compiler); clang (the sanitizer build) orders
  // the blocked kernel's arithmetic differently, so bit identity is not defined there.
  GTEST_SKIP() << "bit identity with Eigen's blocked solve is checked in the GCC build";
#endif
  // The plain DLT writes lu.solve(b8) into the first 8 entries of h by a comma initializer,
  // i.e. into a block of run-time size, which Eigen solves with its blocked triangular solver
  // (not the unrolled substitution of a fixed-size vector): that is the arithmetic to
  // reproduce. Random, ill-conditioned and singular matrices; right-hand sides
  // with exact and signed zeros, huge and tiny entries, and a NaN.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  int n = 0, differs_from_fixed_size = 0;
  for (int k = 0; k < 20000; ++k) {
    Matrix8 A = Matrix8::Random();
    if (k % 3 == 1) A *= std::pow(10.0, 6 * u(rng));
    if (k % 5 == 2) A.col(k % 8) *= 1e-12;
    if (k % 7 == 3) A.row(k % 8).setZero();
    if (k % 9 == 4) A = A.cwiseProduct(Matrix8::Random().cwiseSign().cwiseMax(0));  // sparse
    Vector8 b = Vector8::Random();
    if (k % 4 == 1) b(k % 8) = 0.0;
    if (k % 4 == 2) b(k % 8) = -0.0;
    if (k % 11 == 5) b(k % 8) = 1e300;
    if (k % 13 == 6) b(k % 8) = 1e-300;
    if (k % 500 == 7) b(k % 8) = std::nan("");
    const Eigen::PartialPivLU<Matrix8> lu(A);
    Eigen::Matrix<double, 9, 1> h;
    h << lu.solve(b), 1.0;
    const Vector8 x = lu_solve_as_blocked(lu, b);
    ASSERT_TRUE(same_bits(x, h.head<8>())) << "A =\n" << A << "\nb = " << b.transpose();
    const Vector8 fixed = lu.solve(b);
    if (!same_bits(fixed, x)) ++differs_from_fixed_size;
    ++n;
  }
  EXPECT_EQ(n, 20000);
  // The two Eigen paths round differently, so the test tells them apart.
  EXPECT_GT(differs_from_fixed_size, 1000);
}

// ---- The 4-point estimate without the shortcuts (Eigen's solve into a run-time block, its
// rcond() estimate, the goal normalized at every call), to compare bit for bit.
namespace plain {

bool hartley(const Eigen::Ref<const Eigen::Matrix2Xd>& p, Eigen::Matrix3d* T) {
  const Eigen::Vector2d c = p.rowwise().mean();
  const double mean_dist = (p.colwise() - c).colwise().norm().mean();
  if (!(mean_dist > 1e-12)) return false;
  const double s = std::sqrt(2.0) / mean_dist;
  *T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  return true;
}

bool has_collinear_triple(const Eigen::Ref<const Eigen::Matrix2Xd>& p, const Eigen::Matrix3d& T) {
  Eigen::Matrix<double, 2, 4> q;
  for (int i = 0; i < 4; ++i) q.col(i) = T.topLeftCorner<2, 2>() * p.col(i) + T.topRightCorner<2, 1>();
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
      for (int c = b + 1; c < 4; ++c) {
        const Eigen::Vector2d x = q.col(b) - q.col(a), y = q.col(c) - q.col(a);
        if (std::abs(x.x() * y.y() - x.y() * y.x()) * 0.5 < 1e-9) return true;
      }
  return false;
}

bool four_point_system(const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                       const Eigen::Ref<const Eigen::Matrix2Xd>& current, const Eigen::Matrix3d& Tg,
                       const Eigen::Matrix3d& Tc, Eigen::Matrix3d* H) {
  Matrix8 A8;
  Vector8 b8;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d g = Tg * goal.col(i).homogeneous();
    const Eigen::Vector3d c = Tc * current.col(i).homogeneous();
    Eigen::Matrix<double, 9, 1> r1, r2;
    r1 << 0, 0, 0, -g, c.y() * g;
    r2 << g, 0, 0, 0, -c.x() * g;
    A8.row(2 * i) = r1.head<8>().transpose();
    A8.row(2 * i + 1) = r2.head<8>().transpose();
    b8(2 * i) = -r1(8);
    b8(2 * i + 1) = -r2(8);
  }
  const Eigen::PartialPivLU<Matrix8> lu(A8);
  if (!(lu.rcond() > 1e-10)) return false;
  Eigen::Matrix<double, 9, 1> h;
  h << lu.solve(b8), 1.0;
  h.normalize();
  const Eigen::Matrix3d Hn = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(h.data());
  *H = Tc.inverse() * Hn * Tg;
  return H->allFinite();
}

bool null_vector_dlt(const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                     const Eigen::Ref<const Eigen::Matrix2Xd>& current, const Eigen::Matrix3d& Tg,
                     const Eigen::Matrix3d& Tc, Eigen::Matrix3d* H) {
  Eigen::Matrix<double, 9, 9> AtA = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> r1, r2;
  for (int i = 0; i < goal.cols(); ++i) {
    const Eigen::Vector3d g = Tg * goal.col(i).homogeneous();
    const Eigen::Vector3d c = Tc * current.col(i).homogeneous();
    r1 << 0, 0, 0, -g, c.y() * g;
    r2 << g, 0, 0, 0, -c.x() * g;
    AtA.selfadjointView<Eigen::Lower>().rankUpdate(r1);
    AtA.selfadjointView<Eigen::Lower>().rankUpdate(r2);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> es;
  es.compute(AtA.selfadjointView<Eigen::Lower>());
  if (es.info() != Eigen::Success) return false;
  const auto& ev = es.eigenvalues();
  if (!(ev(8) > 0) || !(ev(1) > 1e-13 * ev(8))) return false;
  const Eigen::Matrix<double, 9, 1> h = es.eigenvectors().col(0);
  const Eigen::Matrix3d Hn = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(h.data());
  *H = Tc.inverse() * Hn * Tg;
  return H->allFinite();
}

// estimate_homography(goal, current, kLinear, H) for 4 points, computed plainly.
HomographyStatus linear4(const Xy& goal, const Xy& current, Eigen::Matrix3d* H) {
  if (!goal.allFinite() || !current.allFinite()) return HomographyStatus::kDegenerate;
  Eigen::Matrix3d Tg, Tc;
  if (!hartley(goal, &Tg) || !hartley(current, &Tc)) return HomographyStatus::kDegenerate;
  if (has_collinear_triple(goal, Tg) || has_collinear_triple(current, Tc))
    return HomographyStatus::kDegenerate;
  if (!four_point_system(goal, current, Tg, Tc, H) && !null_vector_dlt(goal, current, Tg, Tc, H))
    return HomographyStatus::kDegenerate;
  return normalize_euclidean(goal, H) ? HomographyStatus::kOk : HomographyStatus::kDegenerate;
}

}  // namespace plain

// Goal and current images of four points: the paper's square and random quadrilaterals, from
// random poses, with noise, nearly collinear (through the LU's and the collinearity check's
// thresholds), coincident, and not finite.
struct Pair {
  Xy goal, current;
};

std::vector<Pair> test_pairs() {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 1e-3);
  std::vector<Pair> out;
  for (int k = 0; k < 6000; ++k) {
    const Eigen::Matrix3d R = random_rotation(rng, 1.5);
    const Eigen::Vector3d t(0.3 * u(rng), 0.3 * u(rng), 0.6 * u(rng));
    const Eigen::Vector3d n = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 1).normalized();
    Pair p;
    bool ok = true;
    const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    const double jitter = (k % 3 == 0) ? 0.0 : 0.3;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d m(0.02 * (corners[i][0] + jitter * u(rng)),
                              0.02 * (corners[i][1] + jitter * u(rng)), 1);
      const Eigen::Vector3d X = 0.6 * m / n.dot(m);
      const Eigen::Vector3d Xc = R * (X - t);
      ok = ok && Xc.z() > 0.05;
      p.goal.col(i) = X.hnormalized();
      p.current.col(i) = Xc.hnormalized();
      if (k % 4 == 1) p.current.col(i) += Eigen::Vector2d(noise(rng), noise(rng));
    }
    if (!ok) continue;
    if (k % 50 == 7) {  // nearly collinear: point 2 towards the line through 0 and 1
      const double e = std::pow(10.0, -14 + 13 * (0.5 + 0.5 * u(rng)));
      const Eigen::Vector2d mid = 0.5 * (p.current.col(0) + p.current.col(1));
      p.current.col(2) = mid + e * (p.current.col(2) - mid);
    }
    if (k % 50 == 17) p.goal.col(3) = p.goal.col(1);
    if (k % 500 == 27) p.current(1, 2) = std::numeric_limits<double>::infinity();
    out.push_back(p);
  }
  return out;
}

TEST(HomographyReferencePath, FourPointEstimateIsThePlainComputationBitForBit) {
  int ok = 0, degenerate = 0;
  for (const Pair& p : test_pairs()) {
    Eigen::Matrix3d H_plain = Eigen::Matrix3d::Zero(), H = Eigen::Matrix3d::Zero();
    const HomographyStatus s_plain = plain::linear4(p.goal, p.current, &H_plain);
    const HomographyStatus s = estimate_homography(p.goal, p.current, HomographyMethod::kLinear, &H);
    ASSERT_EQ(s, s_plain) << "goal\n" << p.goal << "\ncurrent\n" << p.current;
    if (s != HomographyStatus::kOk) {
      ++degenerate;
      continue;
    }
    ++ok;
    ASSERT_TRUE(same_bits(H, H_plain)) << "goal\n" << p.goal << "\ncurrent\n" << p.current;
  }
  EXPECT_GT(ok, 4000);
  EXPECT_GT(degenerate, 100);
}

TEST(HomographyReferencePath, PreparedGoalGivesTheSameBitsForEveryMethodAndSolver) {
  // One goal prepared once and used with many current images, as a law uses it over an
  // episode, against the goal prepared anew for each.
  const std::vector<Pair> pairs = test_pairs();
  int compared = 0;
  for (size_t k = 0; k + 20 <= pairs.size(); k += 200) {
    const HomographyGoal prepared = prepare_homography_goal(pairs[k].goal);
    for (size_t j = k; j < k + 20; ++j) {
      const Xy& cur = pairs[j].current;
      for (HomographyMethod m : homography_methods())
        for (HomographySolver sv : {HomographySolver::kReference, HomographySolver::kClosedForm}) {
          Eigen::Matrix3d Ha = Eigen::Matrix3d::Zero(), Hb = Eigen::Matrix3d::Zero();
          const HomographyStatus a = estimate_homography(prepared, pairs[k].goal, cur, m, &Ha, sv);
          const HomographyStatus b = estimate_homography(pairs[k].goal, cur, m, &Hb, sv);
          ASSERT_EQ(a, b);
          if (a == HomographyStatus::kOk) {
            ASSERT_TRUE(same_bits(Ha, Hb));
          }
          ++compared;
        }
    }
  }
  EXPECT_GT(compared, 1000);
  // A prepared goal of other points than those given is refused, not silently used.
  Eigen::Matrix<double, 2, 5> g5 = Eigen::Matrix<double, 2, 5>::Random();
  Eigen::Matrix3d H;
  EXPECT_EQ(estimate_homography(prepare_homography_goal(pairs[0].goal), g5, g5,
                                HomographyMethod::kLinear, &H),
            HomographyStatus::kDegenerate);
}

TEST(HomographyReferencePath, TrackerWithPreparedGoalFollowsThePathOfTheUnpreparedOne) {
  // Along a path of poses the tracker's choice depends on its previous normal: two trackers,
  // one preparing the goal at every update and one given it prepared, stay bit for bit equal.
  const std::vector<Pair> pairs = test_pairs();
  for (HomographyMethod m : {HomographyMethod::kLinear, HomographyMethod::kRefined,
                             HomographyMethod::kRefinedTransfer}) {
    HomographyTracker a(m, FirstNormal::kGoalAxis), b(m, FirstNormal::kGoalAxis);
    a.reset(Eigen::Vector3d::UnitZ());
    b.reset(Eigen::Vector3d::UnitZ());
    const Xy goal = pairs[0].goal;
    const HomographyGoal prepared = prepare_homography_goal(goal);
    for (size_t j = 0; j < 600; ++j) {
      // The current image of pair j as seen from pair 0's goal: the homography between them.
      const Xy& cur = pairs[j].current;
      Eigen::Matrix3d Ha, Hb;
      PlanarMotion ma, mb;
      const HomographyStatus sa = a.update(goal, cur, &Ha, &ma);
      const HomographyStatus sb = b.update(prepared, goal, cur, &Hb, &mb);
      ASSERT_EQ(sa, sb);
      if (sa != HomographyStatus::kOk) continue;
      ASSERT_TRUE(same_bits(Ha, Hb));
      ASSERT_TRUE(same_bits(ma.R, mb.R));
      ASSERT_TRUE(same_bits(ma.t_over_d, mb.t_over_d));
      ASSERT_TRUE(same_bits(ma.n, mb.n));
      ASSERT_TRUE(same_bits(a.previous_normal(), b.previous_normal()));
    }
  }
}

}  // namespace
}  // namespace vs
