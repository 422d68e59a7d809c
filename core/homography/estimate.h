// Estimation of the planar homography H of eq. (1), f = H f*, from point correspondences.
//
// Coordinates: normalized image coordinates (x, y) = (X/Z, Y/Z) of the controller's intrinsics,
// one column per point. `goal` holds f* (goal image), `current` holds f (current image), and H
// maps goal points to current points: [x y 1]^T ~ H [x* y* 1]^T.
//
// Scale: H is returned as the *Euclidean* homography of eq. (2), H = R (I - t n^T / d): scaled
// so that its middle singular value is 1 (the middle singular value of R (I - t n^T/d) is 1 for
// any R, t, n, d) and signed so that the depth ratios rho_i = Z_i / Z*_i = (H f*_i)_z are
// positive (points in front of both cameras). decompose_homography() relies on both.
//
// Methods:
//  - kLinear: normalized DLT (Hartley normalization of each point set, the null vector of the
//    9x9 normal matrix A^T A from Eigen's self-adjoint eigensolver). With 4 points in general
//    position the system has an exact solution, so the DLT already interpolates the (noisy)
//    points: its transfer error is zero up to round-off.
//  - kRefined: the DLT result refined by Levenberg-Marquardt (ceres::TinySolver, auto-diff) on
//    the symmetric transfer error sum_i |pi(H f*_i) - f_i|^2 + |pi(H^-1 f_i) - f*_i|^2. With
//    4 points the DLT is already its minimum (zero), so refinement changes nothing beyond
//    round-off; it matters for N > 4 points, where the DLT minimizes an algebraic error.
//  - kRefinedTransfer: the DLT result refined the same way on the transfer error in the current
//    image alone, sum_i |pi(H f*_i) - f_i|^2 (Hartley & Zisserman, Multiple View Geometry, 2nd
//    ed., eq. 4.6). When the goal features are exact, as vsbench's are (a stored reference
//    image), and the current ones carry Gaussian noise, this is the maximum-likelihood cost;
//    the symmetric cost of kRefined also fits the exact goal points to the current image's
//    noise (docs/CONTROLLERS.md, the homography study, measures the difference).
//  - kOpenCV: cv::findHomography(goal, current, 0) (plain least squares; OpenCV runs its own
//    LM refinement only for N > 4).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <string>
#include <vector>

namespace vs {

enum class HomographyMethod { kLinear, kRefined, kRefinedTransfer, kOpenCV };

// "linear", "refined", "refined_transfer", "opencv"
const char* homography_method_name(HomographyMethod m);
bool parse_homography_method(const std::string& s, HomographyMethod* out);
// Every method, in the order above (the spec's choices and the study's default list).
const std::vector<HomographyMethod>& homography_methods();

// How the 4-point homography and the decomposition (decompose.h) are solved. kReference: the
// paths above (the 8x8 LU / eigen-solver DLT, the 3x3 SVD of the decomposition), the default and
// the judge of degeneracy. kClosedForm: with exactly 4 points, H as the projective map of four
// points to four points (after the same Hartley normalization and degeneracy checks), and the
// decomposition from a closed-form symmetric eigen-solve of H^T H, falling back to the reference
// where singular values nearly repeat or H is nearly a rotation. Same solutions to round-off
// (tests/unit/homography_closed_form_test.cpp states the bounds), different last digits, so a
// choice of results, not only of speed (docs/PERFORMANCE.md). Applies to kLinear and the refined
// methods;
// N != 4 and kOpenCV estimate as kReference does.
enum class HomographySolver { kReference, kClosedForm };

const char* homography_solver_name(HomographySolver s);  // "reference", "closed_form"
bool parse_homography_solver(const std::string& s, HomographySolver* out);

enum class HomographyStatus {
  kOk,
  kDegenerate,  // fewer than 4 points, NaN/inf, coincident or collinear points, singular H
};

// Estimates H (see above). On kDegenerate, *H is left unspecified. Never throws.
// Accepts any N >= 4 points; the 4-point case (the paper's target) does not allocate for the
// linear and refined methods.
HomographyStatus estimate_homography(const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                                     const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                                     HomographyMethod method, Eigen::Matrix3d* H,
                                     HomographySolver solver = HomographySolver::kReference);

// The goal image's share of the DLT, fixed over an episode as the goal image is: its Hartley
// normalization T_g, whether it admits a homography at all (at least 4 finite points, not all
// coincident, and with 4 points no 3 collinear), and with 4 points its normalized homogeneous
// points T_g [x* y* 1]^T. A law prepares it once per goal; estimate_homography() given it
// computes what it computes from the goal points alone, by the same operations (the same bits).
struct HomographyGoal {
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();  // T_g
  bool usable = false;
  int num_points = 0;
  Eigen::Matrix<double, 3, 4> normalized4 = Eigen::Matrix<double, 3, 4>::Zero();  // 4 points only
};
HomographyGoal prepare_homography_goal(const Eigen::Ref<const Eigen::Matrix2Xd>& goal);

// The same as above, with `prepared` = prepare_homography_goal(goal) of these goal points.
HomographyStatus estimate_homography(const HomographyGoal& prepared,
                                     const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                                     const Eigen::Ref<const Eigen::Matrix2Xd>& current,
                                     HomographyMethod method, Eigen::Matrix3d* H,
                                     HomographySolver solver = HomographySolver::kReference);

// True only when lu.rcond() > min_rcond, decided without Eigen's estimator (a few solves), or
// false when it cannot be decided so (then ask lu.rcond()): an upper bound B of |(L U)^-1|_1
// from the comparison matrices of the factors, B |A|_1 below 1 / (5 min_rcond).
// `a_l1` = |A|_1, the norm Eigen's estimate divides by. The 4-point DLT's branch on the
// condition of its 8x8 system; declared here for its test.
bool rcond_certainly_above(const Eigen::PartialPivLU<Eigen::Matrix<double, 8, 8>>& lu, double a_l1,
                           double min_rcond);

// lu.solve(b) as Eigen computes it into a block of run-time size (as `h << lu.solve(b), 1.0`
// does, which fixes the 4-point DLT's digits), bit for bit: Eigen's blocked triangular solver
// works on panels of 4 unknowns (SmallPanelWidth, for SSE2 doubles without FMA), substituting
// within a panel and subtracting the panel's dot product, accumulated from 0, from the rows
// past it; the upper solve multiplies by the pivot's reciprocal. Only that arithmetic, without
// the packing and blocking that make Eigen's path cost several times it. Declared here for its
// test, which holds it to Eigen's own path.
Eigen::Matrix<double, 8, 1> lu_solve_as_blocked(
    const Eigen::PartialPivLU<Eigen::Matrix<double, 8, 8>>& lu, const Eigen::Matrix<double, 8, 1>& b);

// Scales H to the Euclidean homography (middle singular value 1, sum of (H f*_i)_z > 0).
// Returns false when H is singular (smallest/largest singular value < 1e-10) or not finite.
bool normalize_euclidean(const Eigen::Ref<const Eigen::Matrix2Xd>& goal, Eigen::Matrix3d* H);

// Symmetric transfer error, in the units of the coordinates (multiply by the focal length in
// pixels for pixels): the root mean square, over points and both directions, of the transfer
// distances |pi(H f*_i) - f_i| and |pi(H^-1 f_i) - f*_i| (pi the perspective division), i.e.
// sqrt(cost / 2N) of the refinement's cost (Hartley & Zisserman's symmetric transfer error).
// +inf if a point maps to infinity.
double symmetric_transfer_error(const Eigen::Matrix3d& H,
                                const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                                const Eigen::Ref<const Eigen::Matrix2Xd>& current);

// Transfer error in the current image: the root mean square over points of |pi(H f*_i) - f_i|,
// i.e. sqrt(cost / N) of kRefinedTransfer's cost. +inf if a point maps to infinity.
double transfer_error(const Eigen::Matrix3d& H, const Eigen::Ref<const Eigen::Matrix2Xd>& goal,
                      const Eigen::Ref<const Eigen::Matrix2Xd>& current);

}  // namespace vs
