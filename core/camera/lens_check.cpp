#include "camera/lens_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace vs {

namespace {

constexpr int kRays = 360;
constexpr int kScanSteps = 400;      // geometric radii per ray, 1e-4 .. r_max (4.7% apart)
constexpr int kBisections = 20;      // the edge to 0.047 / 2^20 ~ 5e-8 of its radius
constexpr int kPointsPerRay = 32;
constexpr double kMinRadius = 1e-4;  // normalized: 0.1 px at f = 1000 px
constexpr double kMaxRadius = 1e4;   // normalized: 89.994 deg off the optical axis

// Which columns of P (camera frame, z > 0) the camera images: inside the fold radius and, on a
// finite image, on it.
std::vector<bool> imaged(const Lens& lens, const Eigen::Matrix3Xd& P) {
  Eigen::Matrix2Xd px(2, P.cols());
  lens.image_px(P, px);
  std::vector<bool> on(static_cast<size_t>(P.cols()));
  for (Eigen::Index i = 0; i < P.cols(); ++i)
    on[static_cast<size_t>(i)] = P(2, i) > 0 && lens.in_field(P.col(i)) &&
                                 px.col(i).allFinite() && lens.on_image(px.col(i));
  return on;
}

Eigen::Vector3d on_ray(double angle, double r) {
  return {r * std::cos(angle), r * std::sin(angle), 1.0};
}

}  // namespace

UndistortionRoundTrip undistortion_round_trip(const Lens& lens,
                                              const Eigen::Ref<const Eigen::Matrix3Xd>& P_cam) {
  UndistortionRoundTrip out;
  if (!lens.distorted()) return out;
  const double r_max = std::min(kMaxRadius, lens.fold_radius() * (1 - 1e-9));
  const double step = std::pow(r_max / kMinRadius, 1.0 / (kScanSteps - 1));

  // The farthest radius each ray images, on the geometric scan...
  Eigen::Matrix3Xd scan(3, kRays * kScanSteps);
  for (int j = 0; j < kRays; ++j)
    for (int k = 0; k < kScanSteps; ++k)
      scan.col(j * kScanSteps + k) = on_ray(2 * M_PI * j / kRays, kMinRadius * std::pow(step, k));
  const std::vector<bool> scanned = imaged(lens, scan);
  std::vector<double> lo(kRays, 0), hi(kRays, 0);
  for (int j = 0; j < kRays; ++j)
    for (int k = kScanSteps - 1; k >= 0; --k)
      if (scanned[static_cast<size_t>(j * kScanSteps + k)]) {
        lo[j] = kMinRadius * std::pow(step, k);
        hi[j] = k + 1 < kScanSteps ? lo[j] * step : lo[j];
        break;
      }
  // ...then bisected between that radius (imaged) and the next (not), every ray at once.
  for (int b = 0; b < kBisections; ++b) {
    Eigen::Matrix3Xd mid(3, kRays);
    for (int j = 0; j < kRays; ++j) mid.col(j) = on_ray(2 * M_PI * j / kRays, 0.5 * (lo[j] + hi[j]));
    const std::vector<bool> in = imaged(lens, mid);
    for (int j = 0; j < kRays; ++j) (in[j] ? lo[j] : hi[j]) = 0.5 * (lo[j] + hi[j]);
  }

  // The points tried: evenly out to each ray's edge, the principal point, and P_cam's.
  std::vector<Eigen::Vector3d> tried = {Eigen::Vector3d(0, 0, 1)};
  for (int j = 0; j < kRays; ++j)
    if (lo[j] > 0)
      for (int i = 1; i <= kPointsPerRay; ++i)
        tried.push_back(on_ray(2 * M_PI * j / kRays, lo[j] * i / kPointsPerRay));
  for (Eigen::Index i = 0; i < P_cam.cols(); ++i)
    if (P_cam(2, i) > 0) tried.push_back(P_cam.col(i));
  Eigen::Matrix3Xd candidates(3, static_cast<Eigen::Index>(tried.size()));
  for (size_t i = 0; i < tried.size(); ++i) candidates.col(static_cast<Eigen::Index>(i)) = tried[i];
  const std::vector<bool> in = imaged(lens, candidates);
  Eigen::Matrix3Xd P(3, std::count(in.begin(), in.end(), true));
  for (size_t i = 0, n = 0; i < in.size(); ++i)
    if (in[i]) P.col(static_cast<Eigen::Index>(n++)) = candidates.col(static_cast<Eigen::Index>(i));
  if (P.cols() == 0) return out;

  Eigen::Matrix2Xd image(2, P.cols());
  lens.image_px(P, image);
  Eigen::Matrix2Xd undistorted = image;
  lens.undistort_px(undistorted);
  const Intrinsics& K = lens.intrinsics();
  out.points = static_cast<int>(P.cols());
  for (Eigen::Index i = 0; i < P.cols(); ++i) {
    const double e = (undistorted.col(i) - K.project(P.col(i))).norm();
    const double err = std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
    if (err > out.worst_px) {
      out.worst_px = err;
      out.worst_image_px = image.col(i);
    }
  }
  return out;
}

}  // namespace vs
