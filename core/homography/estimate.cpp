#include "homography/estimate.h"

#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace vs {

const char* homography_method_name(HomographyMethod m) {
  switch (m) {
    case HomographyMethod::kLinear: return "linear";
    case HomographyMethod::kRefined: return "refined";
    case HomographyMethod::kRefinedTransfer: return "refined_transfer";
    case HomographyMethod::kOpenCV: return "opencv";
  }
  return "?";
}

const std::vector<HomographyMethod>& homography_methods() {
  static const std::vector<HomographyMethod> all = {HomographyMethod::kLinear,
                                                    HomographyMethod::kRefined,
                                                    HomographyMethod::kRefinedTransfer,
                                                    HomographyMethod::kOpenCV};
  return all;
}

bool parse_homography_method(const std::string& s, HomographyMethod* out) {
  for (HomographyMethod m : homography_methods())
    if (s == homography_method_name(m)) {
      *out = m;
      return true;
    }
  return false;
}

const char* homography_solver_name(HomographySolver s) {
  switch (s) {
    case HomographySolver::kReference: return "reference";
    case HomographySolver::kClosedForm: return "closed_form";
  }
  return "?";
}

bool parse_homography_solver(const std::string& s, HomographySolver* out) {
  for (HomographySolver v : {HomographySolver::kReference, HomographySolver::kClosedForm})
    if (s == homography_solver_name(v)) {
      *out = v;
      return true;
    }
  return false;
}

namespace {

// Thresholds for degeneracy, in Hartley-normalized coordinates (centroid 0, mean distance
// sqrt(2), so a healthy triangle of the target has area ~1).
constexpr double kMinTriangleArea = 1e-9;  // 3 of 4 points collinear (or 2 coincident)
constexpr double kMinEigenGap = 1e-13;     // second-smallest / largest eigenvalue of A^T A
constexpr double kMinSingularRatio = 1e-8;  // smallest / largest singular value of H

// Hartley normalization (Hartley & Zisserman, alg. 4.2): the similarity T that moves the
// centroid to 0 and scales the mean distance to sqrt(2). False if all points coincide.
bool hartley(const Eigen::Ref<const Eigen::Matrix2Xd>& p, Eigen::Matrix3d* T) {
  const Eigen::Vector2d c = p.rowwise().mean();
  const double mean_dist = (p.colwise() - c).colwise().norm().mean();
  if (!(mean_dist > 1e-12)) return false;
  const double s = std::sqrt(2.0) / mean_dist;
  *T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  return true;
}

// With exactly 4 points, any 3 collinear points (or 2 coincident) leave H undetermined.
bool has_collinear_triple(const Eigen::Ref<const Eigen::Matrix2Xd>& p, const Eigen::Matrix3d& T) {
  const int n = static_cast<int>(p.cols());
  Eigen::Matrix<double, 2, 4> q;
  for (int i = 0; i < n; ++i) q.col(i) = T.topLeftCorner<2, 2>() * p.col(i) + T.topRightCorner<2, 1>();
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c) {
        const Eigen::Vector2d u = q.col(b) - q.col(a), v = q.col(c) - q.col(a);
        if (std::abs(u.x() * v.y() - u.y() * v.x()) * 0.5 < kMinTriangleArea) return true;
      }
  return false;
}

// The projective map of four points to four points (Hartley & Zisserman, sec. 2.3 / A5.1):
// the map P sending the basis e1, e2, e3 to p1, p2, p3 (scaled by lambda) and [1 1 1] to p4 is
// P = [p1 p2 p3] diag(lambda) with [p1 p2 p3] lambda = p4, so H = P_cur P_goal^-1. Both
// inverses are taken as adjugates (the scale of H is free: normalize_euclidean fixes it).
// No three points collinear (checked before) makes [p1 p2 p3] and P invertible.
bool four_point_map(const Eigen::Matrix<double, 3, 4>& g, const Eigen::Matrix<double, 3, 4>& c,
                    Eigen::Matrix3d* Hn) {
  auto adjugate = [](const Eigen::Matrix3d& m) {
    Eigen::Matrix3d a;
    a.col(0) = m.row(1).cross(m.row(2)).transpose();
    a.col(1) = m.row(2).cross(m.row(0)).transpose();
    a.col(2) = m.row(0).cross(m.row(1)).transpose();
    return a;  // adj(m) m = det(m) I
  };
  auto basis_map = [&](const Eigen::Matrix<double, 3, 4>& p) {
    const Eigen::Matrix3d B = p.leftCols<3>();
    const Eigen::Vector3d lambda = adjugate(B) * p.col(3);  // det(B) times the true lambda
    return Eigen::Matrix3d(B * lambda.asDiagonal());
  };
  const Eigen::Matrix3d Pg = basis_map(g), Pc = basis_map(c);
  *Hn = Pc * adjugate(Pg);
  return Hn->allFinite() && Hn->cwiseAbs().maxCoeff() > 0;
}

// The closed-form four-point map in Hartley-normalized coordinates; false if it fails or is not
// finite (then the linear system decides).
bool closed_form_four_point(const Eigen::Matrix<double, 3, 4>& g,
                            const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                            const Eigen::Matrix3d& Tg, const Eigen::Matrix3d& Tc, Eigen::Matrix3d* H) {
  Eigen::Matrix<double, 3, 4> c;
  for (int i = 0; i < 4; ++i) c.col(i) = Tc * current.col(i).homogeneous();
  Eigen::Matrix3d Hn;
  if (!four_point_map(g, c, &Hn)) return false;
  // Tc is a similarity: its inverse in closed form.
  const double s = Tc(0, 0);
  Eigen::Matrix3d Tc_inv;
  Tc_inv << 1 / s, 0, -Tc(0, 2) / s, 0, 1 / s, -Tc(1, 2) / s, 0, 0, 1;
  *H = Tc_inv * Hn * Tg;
  return H->allFinite();
}

// Four points (the paper's target): A is 8x9 with a one-dimensional null space, and in
// Hartley-normalized coordinates h33 != 0 (it would send the goal centroid, a convex
// combination of visible points, to infinity), so h = [h'; 1] with the 8x8 system
// A' h' = -a9 gives the null vector exactly, at a twentieth of the eigen-solver's cost.
// False for a badly conditioned A' (the eigen-solver then decides, and judges degeneracy).
// `g` holds the normalized goal points (HomographyGoal::normalized4).
bool four_point_system(const Eigen::Matrix<double, 3, 4>& g,
                       const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                       const Eigen::Matrix3d& Tg, const Eigen::Matrix3d& Tc, Eigen::Matrix3d* H) {
  Eigen::Matrix<double, 8, 8> A8;
  Eigen::Matrix<double, 8, 1> b8;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d gi = g.col(i);
    const Eigen::Vector3d c = Tc * current.col(i).homogeneous();
    Eigen::Matrix<double, 9, 1> r1, r2;
    r1 << 0, 0, 0, -gi, c.y() * gi;
    r2 << gi, 0, 0, 0, -c.x() * gi;
    A8.row(2 * i) = r1.head<8>().transpose();
    A8.row(2 * i + 1) = r2.head<8>().transpose();
    b8(2 * i) = -r1(8);
    b8(2 * i + 1) = -r2(8);
  }
  const Eigen::PartialPivLU<Eigen::Matrix<double, 8, 8>> lu(A8);
  constexpr double kMinRcond = 1e-10;
  // The estimate's decision where a bound already gives it (nearly always: these systems are
  // well conditioned), the estimate itself where not.
  const double a_l1 = A8.cwiseAbs().colwise().sum().maxCoeff();
  if (!rcond_certainly_above(lu, a_l1, kMinRcond) && !(lu.rcond() > kMinRcond)) return false;
  Eigen::Matrix<double, 9, 1> h;
  h << lu_solve_as_blocked(lu, b8), 1.0;
  h.normalize();
  const Eigen::Matrix3d Hn = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(h.data());
  *H = Tc.inverse() * Hn * Tg;
  return H->allFinite();
}

// Any number of points: h is the eigenvector of A^T A's smallest eigenvalue.
HomographyStatus null_vector_dlt(const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                                 const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                                 const Eigen::Matrix3d& Tg, const Eigen::Matrix3d& Tc, Eigen::Matrix3d* H) {
  // Each correspondence gives two rows of A h = 0 (from f x (H f*) = 0, h = H row-major);
  // accumulate A^T A directly so nothing depends on N at run time.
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
  if (es.info() != Eigen::Success) return HomographyStatus::kDegenerate;
  const auto& ev = es.eigenvalues();  // ascending
  // A one-dimensional null space is what makes H unique; a second tiny eigenvalue means the
  // configuration (near-collinear points) does not determine H.
  if (!(ev(8) > 0) || !(ev(1) > kMinEigenGap * ev(8))) return HomographyStatus::kDegenerate;
  const Eigen::Matrix<double, 9, 1> h = es.eigenvectors().col(0);
  const Eigen::Matrix3d Hn = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(h.data());
  // Undo the normalization: f ~ Tc^-1 Hn Tg f*.
  *H = Tc.inverse() * Hn * Tg;
  return H->allFinite() ? HomographyStatus::kOk : HomographyStatus::kDegenerate;
}

HomographyStatus dlt(const HomographyGoal& prepared, const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                     const Eigen::Ref<const Eigen::Matrix2Xd>& current, Eigen::Matrix3d* H,
                     HomographySolver solver) {
  const Eigen::Matrix3d& Tg = prepared.T;
  Eigen::Matrix3d Tc;
  if (!prepared.usable || !hartley(current, &Tc)) return HomographyStatus::kDegenerate;
  if (goal.cols() == 4 && has_collinear_triple(current, Tc)) return HomographyStatus::kDegenerate;
  if (goal.cols() == 4 && solver == HomographySolver::kClosedForm &&
      closed_form_four_point(prepared.normalized4, current, Tg, Tc, H))
    return HomographyStatus::kOk;
  if (goal.cols() == 4 && four_point_system(prepared.normalized4, current, Tg, Tc, H))
    return HomographyStatus::kOk;
  return null_vector_dlt(goal, current, Tg, Tc, H);
}

// Transfer residuals, forward f - pi(H f*) and, for the symmetric cost, backward
// f* - pi(adj(H) f), with 8 of the 9 entries of H free: the entry of largest magnitude in the
// initial estimate is held fixed, which removes the scale gauge without ever dividing by a
// near-zero entry.
template <int kResiduals, bool kSymmetric>
struct TransferCost {
  static constexpr int kPerPoint = kSymmetric ? 4 : 2;
  const double* goal;     // column i at goal + gs * i
  const double* current;
  long gs, cs;            // outer strides
  int n;
  int fixed;
  double fixed_value;

  int NumResiduals() const { return kPerPoint * n; }

  template <typename T>
  bool operator()(const T* p, T* r) const {
    T m[9];
    for (int i = 0, k = 0; i < 9; ++i) m[i] = (i == fixed) ? T(fixed_value) : p[k++];
    // adj(H) = det(H) H^-1: the perspective division removes the factor.
    const T a[9] = {m[4] * m[8] - m[5] * m[7], m[2] * m[7] - m[1] * m[8], m[1] * m[5] - m[2] * m[4],
                    m[5] * m[6] - m[3] * m[8], m[0] * m[8] - m[2] * m[6], m[2] * m[3] - m[0] * m[5],
                    m[3] * m[7] - m[4] * m[6], m[1] * m[6] - m[0] * m[7], m[0] * m[4] - m[1] * m[3]};
    for (int i = 0; i < n; ++i) {
      const T gx(goal[gs * i]), gy(goal[gs * i + 1]), cx(current[cs * i]), cy(current[cs * i + 1]);
      const T fw = m[6] * gx + m[7] * gy + m[8];
      r[kPerPoint * i + 0] = (m[0] * gx + m[1] * gy + m[2]) / fw - cx;
      r[kPerPoint * i + 1] = (m[3] * gx + m[4] * gy + m[5]) / fw - cy;
      if constexpr (kSymmetric) {
        const T bw = a[6] * cx + a[7] * cy + a[8];
        r[4 * i + 2] = (a[0] * cx + a[1] * cy + a[2]) / bw - gx;
        r[4 * i + 3] = (a[3] * cx + a[4] * cy + a[5]) / bw - gy;
      }
    }
    return true;
  }
};

// The cost refine<kSymmetric> minimizes, as a root mean square.
template <bool kSymmetric>
double refined_cost(const Eigen::Matrix3d& H, const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                    const Eigen::Ref<const Eigen::Matrix2Xd>& current) {
  return kSymmetric ? symmetric_transfer_error(H, goal, current)
                    : transfer_error(H, goal, current);
}

template <int kResiduals, bool kSymmetric>
void refine(const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
            const Eigen::Ref<const Eigen::Matrix2Xd>& current, Eigen::Matrix3d* H) {
  using Cost = TransferCost<kResiduals, kSymmetric>;
  // Already at round-off (always the case for 4 points in general position, where the DLT
  // interpolates): nothing for LM to do, skip its set-up.
  if (refined_cost<kSymmetric>(*H, goal, current) < 1e-13) return;
  Eigen::Matrix<double, 9, 1> h = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor>(*H).data());
  int fixed = 0;
  h.cwiseAbs().maxCoeff(&fixed);
  Cost cost{goal.data(), current.data(), static_cast<long>(goal.outerStride()),
            static_cast<long>(current.outerStride()), static_cast<int>(goal.cols()), fixed,
            h(fixed)};
  Eigen::Matrix<double, 8, 1> x;
  for (int i = 0, k = 0; i < 9; ++i)
    if (i != fixed) x(k++) = h(i);

  using AutoDiff = ceres::TinySolverAutoDiffFunction<Cost, kResiduals, 8>;
  AutoDiff f(cost);
  ceres::TinySolver<AutoDiff> solver;
  solver.options.max_num_iterations = 20;
  // Normalized coordinates are ~0.1 and a pixel is ~1e-3 of them: absolute tolerances small
  // enough not to stop before the pixel-level optimum.
  solver.options.gradient_tolerance = 1e-18;
  solver.options.parameter_tolerance = 1e-12;
  solver.options.function_tolerance = 1e-12;
  solver.options.cost_threshold = 1e-30;
  solver.Solve(f, &x);
  if (!x.allFinite()) return;  // keep the DLT result
  Eigen::Matrix<double, 9, 1> hr;
  for (int i = 0, k = 0; i < 9; ++i) hr(i) = (i == fixed) ? h(fixed) : x(k++);
  const Eigen::Matrix3d Hr = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(hr.data());
  // Accept the refinement only if it did not make the error worse (LM never should).
  if (refined_cost<kSymmetric>(Hr, goal, current) <= refined_cost<kSymmetric>(*H, goal, current))
    *H = Hr;
}

HomographyStatus opencv(const HomographyGoal& prepared, const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                        const Eigen::Ref<const Eigen::Matrix2Xd>& current, Eigen::Matrix3d* H) {
  const int n = static_cast<int>(goal.cols());
  Eigen::Matrix3d Tc;
  if (!prepared.usable || !hartley(current, &Tc)) return HomographyStatus::kDegenerate;
  if (n == 4 && has_collinear_triple(current, Tc)) return HomographyStatus::kDegenerate;
  try {
    cv::Mat src(n, 1, CV_64FC2), dst(n, 1, CV_64FC2);
    for (int i = 0; i < n; ++i) {
      src.at<cv::Vec2d>(i) = cv::Vec2d(goal(0, i), goal(1, i));
      dst.at<cv::Vec2d>(i) = cv::Vec2d(current(0, i), current(1, i));
    }
    const cv::Mat Hcv = cv::findHomography(src, dst, 0);
    if (Hcv.empty() || Hcv.rows != 3 || Hcv.cols != 3) return HomographyStatus::kDegenerate;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) (*H)(r, c) = Hcv.at<double>(r, c);
  } catch (const cv::Exception&) {
    return HomographyStatus::kDegenerate;
  }
  return H->allFinite() ? HomographyStatus::kOk : HomographyStatus::kDegenerate;
}

}  // namespace

bool normalize_euclidean(const Eigen::Ref<const Eigen::Matrix2Xd>& goal, Eigen::Matrix3d* H) {
  if (!H->allFinite()) return false;
  // Singular values from the eigenvalues of H^T H in closed form (a tenth of a 3x3 SVD's
  // cost); its absolute accuracy, ~1e-16 of the largest, bounds the degeneracy test below.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(H->transpose() * *H, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  if (!(ev(2) > 0) || !(ev(0) > kMinSingularRatio * kMinSingularRatio * ev(2))) return false;
  const Eigen::Vector3d sv(std::sqrt(ev(2)), std::sqrt(ev(1)), std::sqrt(ev(0)));
  // eq. (2): sigma_2(R (I - t n^T/d)) = 1, because (I - t n^T/d) leaves the vector
  // orthogonal to t and n unchanged and R is orthogonal.
  *H /= sv(1);
  // rho_i = Z_i / Z*_i = (H f*_i)_z must be positive for points in front of both cameras.
  double s = 0;
  for (int i = 0; i < goal.cols(); ++i) s += H->row(2).dot(goal.col(i).homogeneous());
  if (s < 0) *H = -*H;
  return true;
}

double symmetric_transfer_error(const Eigen::Matrix3d& H,
                                const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                                const Eigen::Ref<const Eigen::Matrix2Xd>& current) {
  const Eigen::Matrix3d A = H.inverse();
  double sum = 0;
  for (int i = 0; i < goal.cols(); ++i) {
    const Eigen::Vector3d f = H * goal.col(i).homogeneous();
    const Eigen::Vector3d b = A * current.col(i).homogeneous();
    if (f.z() == 0 || b.z() == 0) return std::numeric_limits<double>::infinity();
    sum += (f.hnormalized() - current.col(i)).squaredNorm() + (b.hnormalized() - goal.col(i)).squaredNorm();
  }
  return std::sqrt(sum / (2.0 * static_cast<double>(goal.cols())));
}

double transfer_error(const Eigen::Matrix3d& H, const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                      const Eigen::Ref<const Eigen::Matrix2Xd>& current) {
  double sum = 0;
  for (int i = 0; i < goal.cols(); ++i) {
    const Eigen::Vector3d f = H * goal.col(i).homogeneous();
    if (f.z() == 0) return std::numeric_limits<double>::infinity();
    sum += (f.hnormalized() - current.col(i)).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(goal.cols()));
}

HomographyGoal prepare_homography_goal(const Eigen::Ref<const Eigen::Matrix2Xd>& goal) {
  HomographyGoal p;
  p.num_points = static_cast<int>(goal.cols());
  if (goal.cols() < 4 || !goal.allFinite() || !hartley(goal, &p.T)) return p;
  if (goal.cols() == 4) {
    if (has_collinear_triple(goal, p.T)) return p;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d g = p.T * goal.col(i).homogeneous();
      p.normalized4.col(i) = g;
    }
  }
  p.usable = true;
  return p;
}

bool rcond_certainly_above(const Eigen::PartialPivLU<Eigen::Matrix<double, 8, 8>>& lu, double a_l1,
                           double min_rcond) {
  // Eigen's estimate is (1 / est) / |A|_1, est the largest |v|_1 of a few solves v of
  // (L U) v = x, |x|_1 = 1, with the computed factors. Each computed v solves (L U + F) v = x
  // with |F| <= gamma |L| |U| (gamma = 3n u for both substitutions; Higham, Accuracy and
  // Stability of Numerical Algorithms, thm. 9.4), so est <= B / (1 - B |F|_1) for any
  // B >= |(L U)^-1|_1. For a triangular T, |T^-1| <= M(T)^-1 entrywise, M(T) its comparison
  // matrix (|diagonal|, -|off-diagonal|; ibid. thm. 8.12), and |M(T)^-1|_1 = max(M(T)^-T e):
  // one substitution of positive terms, computed to a relative n u. Hence
  // B = max(M(U)^-T e) max(M(L)^-T e); with B gamma |L|_1 |U|_1 <= 0.1, est <= 1.12 B, and
  // B |A|_1 <= 1 / (5 min_rcond) gives an estimate above 4 min_rcond. A factor that is not
  // finite or has a zero pivot fails a comparison below.
  using Matrix8 = Eigen::Matrix<double, 8, 8>;
  using Vector8 = Eigen::Matrix<double, 8, 1>;
  const Matrix8& LU = lu.matrixLU();
  Matrix8 M = -LU.cwiseAbs();
  M.diagonal() = LU.diagonal().cwiseAbs();
  const Vector8 e = Vector8::Ones();
  const Vector8 y_u = M.triangularView<Eigen::Upper>().transpose().solve(e);
  const Vector8 y_l = M.triangularView<Eigen::UnitLower>().transpose().solve(e);
  const double B = y_u.maxCoeff() * y_l.maxCoeff();
  const double lu_l1 = LU.cwiseAbs().colwise().sum().maxCoeff();  // >= |U|_1, and |L|_1 - 1
  constexpr double kGamma = 3 * 8 * 1.2e-16;
  return a_l1 > 0 && B * a_l1 <= 1 / (5 * min_rcond) &&
         B * kGamma * (1 + lu_l1) * lu_l1 <= 0.1;
}

Eigen::Matrix<double, 8, 1> lu_solve_as_blocked(
    const Eigen::PartialPivLU<Eigen::Matrix<double, 8, 8>>& lu, const Eigen::Matrix<double, 8, 1>& b) {
  // Eigen's triangular_solve_matrix with one right-hand side, kc = 8 and panels of 4: the
  // columns of a panel update the rows of the panel one after the other (r -= x_i l_ri); the
  // rows past the panel receive r = -acc + r once, acc = ((0 + l_r0 x0) + l_r1 x1) + ..., as its
  // gebp kernel accumulates and applies alpha = -1. Each operation below is one of those, in
  // the same order (no contraction into FMA: the build targets SSE2).
  constexpr int kPanel = 4;
  const Eigen::Matrix<double, 8, 8>& LU = lu.matrixLU();
  Eigen::Matrix<double, 8, 1> x = lu.permutationP() * b;
  // L y = P b, L unit lower: panels {0..3}, {4..7}.
  for (int p = 0; p < 8; p += kPanel) {
    for (int i = p; i < p + kPanel; ++i)
      for (int r = i + 1; r < p + kPanel; ++r) x(r) -= x(i) * LU(r, i);
    for (int r = p + kPanel; r < 8 && p == 0; ++r) {
      double acc = 0;
      for (int k = p; k < p + kPanel; ++k) acc += LU(r, k) * x(k);
      x(r) = -acc + x(r);
    }
  }
  // U x = y, U upper: panels {7..4}, {3..0}, each from its last row up.
  for (int p = 8; p > 0; p -= kPanel) {
    for (int i = p - 1; i >= p - kPanel; --i) {
      x(i) *= 1.0 / LU(i, i);
      for (int r = p - kPanel; r < i; ++r) x(r) -= x(i) * LU(r, i);
    }
    for (int r = 0; r < p - kPanel && p == 8; ++r) {
      double acc = 0;
      for (int k = p - kPanel; k < p; ++k) acc += LU(r, k) * x(k);
      x(r) = -acc + x(r);
    }
  }
  return x;
}

HomographyStatus estimate_homography(const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                                     const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                                     HomographyMethod method, Eigen::Matrix3d* H,
                                     HomographySolver solver) {
  return estimate_homography(prepare_homography_goal(goal), goal, current, method, H, solver);
}

HomographyStatus estimate_homography(const HomographyGoal& prepared,
                                     const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                                     const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                                     HomographyMethod method, Eigen::Matrix3d* H,
                                     HomographySolver solver) {
  if (goal.cols() < 4 || goal.cols() != current.cols() || prepared.num_points != goal.cols() ||
      !prepared.usable || !current.allFinite())
    return HomographyStatus::kDegenerate;
  HomographyStatus st = method == HomographyMethod::kOpenCV
                            ? opencv(prepared, goal, current, H)
                            : dlt(prepared, goal, current, H, solver);
  if (st != HomographyStatus::kOk) return st;
  if (!normalize_euclidean(goal, H)) return HomographyStatus::kDegenerate;
  if (method == HomographyMethod::kRefined || method == HomographyMethod::kRefinedTransfer) {
    const bool symmetric = method == HomographyMethod::kRefined;
    if (goal.cols() == 4)
      symmetric ? refine<16, true>(goal, current, H) : refine<8, false>(goal, current, H);
    else
      symmetric ? refine<Eigen::Dynamic, true>(goal, current, H)
                : refine<Eigen::Dynamic, false>(goal, current, H);
    if (!normalize_euclidean(goal, H)) return HomographyStatus::kDegenerate;
  }
  return HomographyStatus::kOk;
}

}  // namespace vs
