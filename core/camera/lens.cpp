#include "camera/lens.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>

namespace vs {

namespace {

cv::Matx33d camera_matrix(const Intrinsics& K) {
  return {K.focal_px, 0, K.u0_px, 0, K.focal_px, K.v0_px, 0, 0, 1};
}
cv::Vec<double, 5> coefficients(const Distortion& d) { return {d.k1, d.k2, d.p1, d.p2, d.k3}; }

// OpenCV on Eigen storage: column-major 3xN and 2xN matrices without gaps are N points of 3
// and 2 contiguous doubles, OpenCV's Nx1 multi-channel layout, so the Mats wrap the Eigen
// storage (projectPoints only reads the points; undistortPoints reads `in`, writes `out`).
void project_contiguous(const Intrinsics& K, const Distortion& d, const double* P_cam, double* px,
                        int n) {
  cv::Mat obj(n, 1, CV_64FC3, const_cast<double*>(P_cam)), img(n, 1, CV_64FC2, px);
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(K),
                    coefficients(d), img);
}

void undistort_contiguous(const Intrinsics& intrinsics, const Distortion& d, const double* in,
                          double* out, int n) {
  cv::Mat src(n, 1, CV_64FC2, const_cast<double*>(in)), dst(n, 1, CV_64FC2, out);
  const cv::Matx33d K = camera_matrix(intrinsics);
  // OpenCV's fixed-point iteration; its EPS test is the reprojection error in normalized
  // coordinates. 1e-12 there is ~1e-9 px, below anything the metrics print.
  cv::undistortPoints(src, dst, K, coefficients(d), cv::noArray(), K,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));
}

}  // namespace

double distorted_radius(const Distortion& d, double r) {
  const double r2 = r * r;
  return r * (1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3)));
}

double fold_radius(const Distortion& d) {
  for (int i = 1; i <= 100000; ++i) {
    const double r = 1e-4 * i, r2 = r * r;
    if (!(1 + r2 * (3 * d.k1 + r2 * (5 * d.k2 + r2 * 7 * d.k3)) > 0)) return r;
  }
  // Beyond r = 10 (wide-angle lenses, whose image corners lie there): the smallest root
  // s = r^2 > 100 of the derivative 1 + 3 k1 s + 5 k2 s^2 + 7 k3 s^3, from the eigenvalues of
  // its companion matrix; none: the map never folds.
  const double c[4] = {1, 3 * d.k1, 5 * d.k2, 7 * d.k3};
  int degree = 3;
  while (degree > 0 && c[degree] == 0) --degree;
  double fold_s = std::numeric_limits<double>::infinity();
  if (degree > 0) {
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(degree, degree);
    for (int i = 1; i < degree; ++i) companion(i, i - 1) = 1;
    for (int i = 0; i < degree; ++i) companion(i, degree - 1) = -c[i] / c[degree];
    const Eigen::VectorXcd roots = companion.eigenvalues();
    for (int i = 0; i < degree; ++i)
      if (std::abs(roots[i].imag()) <= 1e-9 * std::abs(roots[i]) && roots[i].real() > 100)
        fold_s = std::min(fold_s, roots[i].real());
  }
  return std::sqrt(fold_s);
}

Lens::Lens(const Intrinsics& K, const Distortion& d, bool undistort)
    : K_(K), d_(d), undistort_(undistort), fold_radius_(d.any() ? vs::fold_radius(d)
                                                                : std::numeric_limits<double>::infinity()) {}

void Lens::image_px(const Eigen::Ref<const Eigen::Matrix3Xd>& P, Eigen::Ref<Eigen::Matrix2Xd> px) const {
  const int n = static_cast<int>(P.cols());
  if (!distorted()) {
    for (int i = 0; i < n; ++i) px.col(i) = K_.project(P.col(i));
    return;
  }
  if (P.outerStride() == 3 && px.outerStride() == 2) {
    project_contiguous(K_, d_, P.data(), px.data(), n);
  } else {  // contiguous copies, whatever the Refs' strides
    const Eigen::Matrix3Xd Pc = P;
    Eigen::Matrix2Xd out(2, n);
    project_contiguous(K_, d_, Pc.data(), out.data(), n);
    px = out;
  }
}

void Lens::undistort_px(Eigen::Ref<Eigen::Matrix2Xd> px) const {
  if (!distorted()) return;
  const int n = static_cast<int>(px.cols());
  if (n <= kMaxTargetPoints && px.outerStride() == 2) {
    const FeaturesN in = px;  // a target's points fit inside the matrix (camera/features.h)
    undistort_contiguous(K_, d_, in.data(), px.data(), n);
  } else {
    const Eigen::Matrix2Xd in = px;
    Eigen::Matrix2Xd out(2, n);
    undistort_contiguous(K_, d_, in.data(), out.data(), n);
    px = out;
  }
}

}  // namespace vs
