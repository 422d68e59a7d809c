#include "homography/decompose.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace vs {

namespace {
// sigma_1^2 - sigma_3^2 below this: H is a rotation to round-off, t/d = 0, n unobservable.
constexpr double kPureRotation = 1e-10;

// The solutions for H = H_in / sigma_2 from V (columns: right singular vectors of H_in,
// sigma_1 >= sigma_2 >= sigma_3) and s1 = (sigma_1/sigma_2)^2, s3 = (sigma_3/sigma_2)^2, when H
// is not a rotation.
bool solutions_from_v(const Eigen::Matrix3d& H, const Eigen::Matrix3d& V, double s1, double s3,
                      HomographyDecomposition* out);

}  // namespace

bool decompose_homography(const Eigen::Matrix3d& H_in, const Eigen::Vector3d& fallback_normal,
                          HomographyDecomposition* out, HomographySolver solver) {
  out->count = 0;
  out->pure_rotation = false;
  if (!H_in.allFinite()) return false;
  if (solver == HomographySolver::kClosedForm) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(H_in.transpose() * H_in);
    const Eigen::Vector3d ev = es.eigenvalues();  // ascending: sigma_3^2, sigma_2^2, sigma_1^2
    const double tie = kClosedFormTie * ev(2);
    if (ev(0) >= 0 && ev(1) > 0 && ev(2) - ev(1) > tie && ev(1) - ev(0) > tie) {
      const double sigma2 = std::sqrt(ev(1));
      const Eigen::Matrix3d H = H_in / sigma2;
      Eigen::Matrix3d V;
      V << es.eigenvectors().col(2), es.eigenvectors().col(1), es.eigenvectors().col(0);
      return solutions_from_v(H, V, ev(2) / ev(1), ev(0) / ev(1), out);
    }
    // Near-repeated singular values or a near-rotation: the reference below.
  }
  // Only the pure rotation needs U. JacobiSVD applies the same rotations to its work matrix
  // whether or not it accumulates U, so the singular values and V are the same bits without it
  // (tests/unit/homography_reference_path_test.cpp); U is computed in that branch alone.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H_in, Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  if (!(sv(1) > 0)) return false;
  const Eigen::Matrix3d H = H_in / sv(1);  // idempotent for a Euclidean homography
  const double s1 = (sv(0) / sv(1)) * (sv(0) / sv(1)), s3 = (sv(2) / sv(1)) * (sv(2) / sv(1));

  if (s1 - s3 < kPureRotation) {
    // H = R: project onto SO(3) (U V^T of its SVD; det is +1 for a Euclidean H near R).
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd_uv(H_in, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d R = svd_uv.matrixU() * svd_uv.matrixV().transpose();
    if (R.determinant() < 0) return false;
    out->pure_rotation = true;
    out->count = 1;
    PlanarMotion& m = out->solutions[0];
    m.R = R;
    m.t_over_d = -R.transpose() * Eigen::Vector3d::Zero();
    m.n = fallback_normal.normalized();
    return true;
  }
  return solutions_from_v(H, svd.matrixV(), s1, s3, out);
}

namespace {

bool solutions_from_v(const Eigen::Matrix3d& H, const Eigen::Matrix3d& V, double s1, double s3,
                      HomographyDecomposition* out) {
  // Ma et al. work with H = R + T N^T (frame 1 = goal, X = R X* + T, N^T X* = d, T := T/d).
  // In the paper's form (eq. 2), T = -R t, so t/d = -R^T T.
  auto store = [&](int k, const Eigen::Matrix3d& R, const Eigen::Vector3d& T,
                   const Eigen::Vector3d& N) {
    PlanarMotion& m = out->solutions[k];
    m.R = R;
    m.t_over_d = -R.transpose() * T;
    m.n = N;
  };

  // H^T H = V diag(s1, 1, s3) V^T. The vectors u1, u2 in span(v1, v3) whose lengths H
  // preserves, together with v2 (also preserved), give two orthonormal frames U_k that H maps
  // to orthonormal frames W_k; R_k = W_k U_k^T and N_k is normal to the preserved plane.
  const Eigen::Vector3d v1 = V.col(0), v2 = V.col(1), v3 = V.col(2);
  // Ties sigma_1 = sigma_2 (pure advance along the normal) or sigma_2 = sigma_3 (pure
  // retreat) are exact in the geometry but leave round-off of ~1e-16 in s1 - 1 or 1 - s3, which
  // the square root would amplify to ~1e-8 in n: treat differences at round-off level as 0.
  constexpr double kTie = 1e-14;
  const double a = 1.0 - s3 > kTie ? std::sqrt(1.0 - s3) : 0.0;
  const double b = s1 - 1.0 > kTie ? std::sqrt(s1 - 1.0) : 0.0;
  const double c = std::sqrt(s1 - s3);
  const Eigen::Vector3d u[2] = {(a * v1 + b * v3) / c, (a * v1 - b * v3) / c};
  for (int k = 0; k < 2; ++k) {
    Eigen::Matrix3d U, W;
    U << v2, u[k], v2.cross(u[k]);
    const Eigen::Vector3d Hv2 = H * v2, Hu = H * u[k];
    W << Hv2, Hu, Hv2.cross(Hu);
    const Eigen::Matrix3d R = W * U.transpose();
    const Eigen::Vector3d N = v2.cross(u[k]).normalized();
    const Eigen::Vector3d T = (H - R) * N;
    store(2 * k, R, T, N);
    store(2 * k + 1, R, -T, -N);
  }
  out->count = 4;
  for (int k = 0; k < 4; ++k)
    if (!out->solutions[k].R.allFinite() || !out->solutions[k].t_over_d.allFinite() ||
        !out->solutions[k].n.allFinite())
      return false;
  return true;
}

}  // namespace

int select_solution(const HomographyDecomposition& dec,
                    const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                    const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                    const Eigen::Vector3d& n_ref) {
  int best_both = -1, best_goal = -1, best_any = -1;
  double score_both = -2, score_goal = -2, score_any = -2;
  for (int k = 0; k < dec.count; ++k) {
    const PlanarMotion& m = dec.solutions[k];
    bool in_goal = true, in_current = true;
    const Eigen::Vector3d nc = m.R * m.n;
    const double dcur_over_d = 1.0 - m.n.dot(m.t_over_d);
    for (int i = 0; i < goal.cols(); ++i) {
      in_goal = in_goal && m.n.dot(goal.col(i).homogeneous()) > 0;
      in_current = in_current && dcur_over_d * nc.dot(current.col(i).homogeneous()) > 0;
    }
    const double score = m.n.dot(n_ref);
    if (score > score_any) {
      score_any = score;
      best_any = k;
    }
    if (!in_goal) continue;
    if (score > score_goal) {
      score_goal = score;
      best_goal = k;
    }
    if (in_current && score > score_both) {
      score_both = score;
      best_both = k;
    }
  }
  // When t/d is at noise level (a pure rotation seen through pixel noise) the normal is
  // unobservable and may put no solution's points in front; the motion is then still
  // well defined by R, so fall back to the normal closest to the reference rather than
  // declaring the frame degenerate.
  if (best_both >= 0) return best_both;
  if (best_goal >= 0) return best_goal;
  return best_any;
}

const char* first_normal_name(FirstNormal f) {
  switch (f) {
    case FirstNormal::kGoalAxis: return "goal_axis";
    case FirstNormal::kGoalNormal: return "goal_normal";
  }
  return "?";
}

bool parse_first_normal(const std::string& s, FirstNormal* out) {
  for (FirstNormal f : {FirstNormal::kGoalAxis, FirstNormal::kGoalNormal})
    if (s == first_normal_name(f)) {
      *out = f;
      return true;
    }
  return false;
}

}  // namespace vs
