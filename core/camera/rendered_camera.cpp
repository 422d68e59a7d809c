#include "camera/rendered_camera.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace vs {

namespace {
constexpr int kShift = 8;  // fillPoly sub-pixel bits: vertices at 1/256 px
constexpr double kScale = 1 << kShift;
}  // namespace

RenderedCamera::RenderedCamera(const Lens& lens, const RenderConfig& cfg)
    : lens_(lens), K_(lens.intrinsics()), cfg_(cfg), dots_(std::make_unique<Dots>()),
      found_(std::make_unique<Found>()), rng_(0) {
  cfg_.rim_vertices = std::clamp(cfg_.rim_vertices, 8, kMaxRimVertices);
  cfg_.supersample = std::clamp(cfg_.supersample, 1, 16);
  const int w = std::max(K_.width_px, 1), h = std::max(K_.height_px, 1);
  image_.create(h, w, CV_8UC1);
  image_.setTo(cfg_.background_grey);
}

void RenderedCamera::reset(std::uint64_t seed) { rng_.seed(seed); }

// Each dot's rim in the image and its bounding box. False when a dot cannot be seen whole: a
// rim point behind the camera or within border_margin_px of the image edge (its index in *lost).
template <int Cols>
bool RenderedCamera::project_dots(const Points3Of<Cols>& P, Dots* dots, int* lost) const {
  // In-plane axes of the target plane (camera frame): from the square's corners; for N points
  // (and four points of which 0, 1 and 3 are on one line) the normal of their least-squares
  // plane and the direction from point 0 to point 1 in it.
  Eigen::Vector3d e1 = (P.col(1) - P.col(0)).normalized();
  Eigen::Vector3d n;
  bool corners_span_plane = false;
  if constexpr (Cols == kNumPoints) {
    n = (P.col(1) - P.col(0)).cross(P.col(3) - P.col(0));
    corners_span_plane =
        n.norm() > 1e-6 * (P.col(1) - P.col(0)).norm() * (P.col(3) - P.col(0)).norm();
  }
  if (corners_span_plane) {
    n.normalize();
  } else {
    const Eigen::Vector3d c = P.rowwise().mean();
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (int i = 0; i < P.cols(); ++i) S += (P.col(i) - c) * (P.col(i) - c).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(S);
    n = es.eigenvectors().col(0).normalized();
    e1 = (e1 - n * n.dot(e1)).normalized();
  }
  const Eigen::Vector3d e2 = n.cross(e1);
  dots->n = static_cast<int>(P.cols());

  const int W = K_.width_px, H = K_.height_px, m = cfg_.border_margin_px;
  const int nv = cfg_.rim_vertices;
  auto lose = [lost](int i) {
    if (lost) *lost = i;
    return false;
  };
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxRimVertices> X(3, nv);
  Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxRimVertices> px(2, nv);
  for (int i = 0; i < dots->n; ++i) {
    Eigen::Vector4d& box = dots->box[i];
    box << W, -1, H, -1;
    for (int k = 0; k < nv; ++k) {
      const double phi = 2.0 * M_PI * k / nv;
      X.col(k) = P.col(i) + cfg_.dot_radius_m * (std::cos(phi) * e1 + std::sin(phi) * e2);
      const bool seen = X(2, k) > 1e-9 &&          // the rim in front of the camera
                        lens_.in_field(X.col(k));   // and inside the distortion's fold radius
      if (!seen) return lose(i);
    }
    lens_.image_px(X, px);  // through the lens' distortion (the pinhole's without)
    for (int k = 0; k < nv; ++k) {
      const double u = px(0, k), v = px(1, k);
      // Lost when any part of the dot is cut by the image edge.
      if (!(u >= m && u <= W - 1 - m && v >= m && v <= H - 1 - m)) return lose(i);
      box[0] = std::min(box[0], u);
      box[1] = std::max(box[1], u);
      box[2] = std::min(box[2], v);
      box[3] = std::max(box[3], v);
      dots->rim[i][k] = px.col(k);
    }
  }
  return true;
}

// Renders the frame. OpenCV's anti-aliased polygon fill is accurate horizontally but quantizes
// vertical coverage (centroids off by up to 0.1 px in v, measured), so each dot is drawn S times
// larger into its own patch and area-averaged down: each pixel then holds its coverage to
// 1/S^2, and the centroid bias shrinks by about S. Returns the window around the dots, where
// detection and sensor noise are confined (the rest of the frame is background that the
// tracker never looks at).
cv::Rect RenderedCamera::render_dots(const Dots& dots) {
  const int W = K_.width_px, H = K_.height_px;
  const int nv = cfg_.rim_vertices;
  // Only the last frame's window holds anything but background: clear just that.
  if (dirty_.area() > 0) image_(dirty_).setTo(cfg_.background_grey);
  dirty_ = cv::Rect();
  const int S = cfg_.supersample;
  const cv::Scalar dot(cfg_.dot_grey);
  double u_lo = W, u_hi = -1, v_lo = H, v_hi = -1;
  for (int i = 0; i < dots.n && !cancelled(); ++i) {
    const Eigen::Vector4d& box = dots.box[i];
    u_lo = std::min(u_lo, box[0]);
    u_hi = std::max(u_hi, box[1]);
    v_lo = std::min(v_lo, box[2]);
    v_hi = std::max(v_hi, box[3]);
    const int px0 = std::max(0, static_cast<int>(std::floor(box[0])) - 1);
    const int py0 = std::max(0, static_cast<int>(std::floor(box[2])) - 1);
    const int px1 = std::min(W - 1, static_cast<int>(std::ceil(box[1])) + 1);
    const int py1 = std::min(H - 1, static_cast<int>(std::ceil(box[3])) + 1);
    const cv::Rect r(px0, py0, px1 - px0 + 1, py1 - py0 + 1);
    // Pixel (c, r) covers [c - 1/2, c + 1/2]; super-pixel C of the patch starting at px0 has
    // its centre at px0 - 1/2 + (C + 1/2)/S, so x maps to (x - px0 + 1/2) S - 1/2.
    std::array<cv::Point, kMaxRimVertices> pts;
    for (int k = 0; k < nv; ++k) {
      const double X = (dots.rim[i][k].x() - px0 + 0.5) * S - 0.5;
      const double Y = (dots.rim[i][k].y() - py0 + 0.5) * S - 0.5;
      pts[k] = cv::Point(static_cast<int>(std::lround(X * kScale)),
                         static_cast<int>(std::lround(Y * kScale)));
    }
    super_.create(r.height * S, r.width * S, CV_8UC1);
    super_.setTo(cfg_.background_grey);
    const cv::Point* p = pts.data();
    cv::fillPoly(super_, &p, &nv, 1, dot, cv::LINE_AA, kShift);
    cv::resize(super_, patch_, r.size(), 0, 0, cv::INTER_AREA);
    cv::Mat dst = image_(r);
    cv::max(dst, patch_, dst);  // dots never overlap unless they merge (then: lost, in detect)
  }

  if (cancelled()) {  // some dots drawn: the next frame clears the whole image
    dirty_ = cv::Rect(0, 0, W, H);
    return dirty_;
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(u_lo)) - 3);
  const int y0 = std::max(0, static_cast<int>(std::floor(v_lo)) - 3);
  const int x1 = std::min(W - 1, static_cast<int>(std::ceil(u_hi)) + 3);
  const int y1 = std::min(H - 1, static_cast<int>(std::ceil(v_hi)) + 3);
  const cv::Rect win(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  dirty_ = win;
  return win;
}

// Gaussian sensor noise of noise_sigma_grey per pixel of `roi`. Box-Muller on our own uniform
// draws, as in PixelNoise: the same on every platform.
void RenderedCamera::add_sensor_noise(cv::Mat roi) {
  const double s = cfg_.noise_sigma_grey;
  for (int r = 0; r < roi.rows; ++r) {
    if (r % 64 == 0 && cancelled()) return;  // 64 rows of 8192 pixels: about 5 ms
    std::uint8_t* row = roi.ptr<std::uint8_t>(r);
    for (int c = 0; c < roi.cols; c += 2) {
      const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
      const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
      const double rad = s * std::sqrt(-2.0 * std::log(u1));
      row[c] = cv::saturate_cast<std::uint8_t>(row[c] + rad * std::cos(2.0 * M_PI * u2));
      if (c + 1 < roi.cols)
        row[c + 1] = cv::saturate_cast<std::uint8_t>(row[c + 1] + rad * std::sin(2.0 * M_PI * u2));
    }
  }
}

// Threshold, connected components, and the grey-weighted centroid (image pixels) of each
// large-enough component in the window `win` of the frame. False unless exactly n.
bool RenderedCamera::detect_dots(const cv::Rect& win, int n, Found* found) {
  const cv::Mat roi = image_(win);
  cv::threshold(roi, binary_, cfg_.threshold_grey, 255, cv::THRESH_BINARY);
  const int nlab = cv::connectedComponentsWithStats(binary_, labels_, stats_, centroids_, 8, CV_32S);
  int nfound = 0;
  for (int l = 1; l < nlab; ++l) {
    if (stats_.at<int>(l, cv::CC_STAT_AREA) < cfg_.min_area_px) continue;
    if (nfound == n) return false;  // too many blobs
    const int bx0 = std::max(0, stats_.at<int>(l, cv::CC_STAT_LEFT) - 1);
    const int by0 = std::max(0, stats_.at<int>(l, cv::CC_STAT_TOP) - 1);
    const int bx1 = std::min(roi.cols - 1, stats_.at<int>(l, cv::CC_STAT_LEFT) +
                                               stats_.at<int>(l, cv::CC_STAT_WIDTH));
    const int by1 = std::min(roi.rows - 1, stats_.at<int>(l, cv::CC_STAT_TOP) +
                                               stats_.at<int>(l, cv::CC_STAT_HEIGHT));
    double m00 = 0, m10 = 0, m01 = 0;
    for (int r = by0; r <= by1; ++r) {
      const std::uint8_t* g = roi.ptr<std::uint8_t>(r);
      const int* lab = labels_.ptr<int>(r);
      for (int c = bx0; c <= bx1; ++c) {
        if (lab[c] != l && lab[c] != 0) continue;  // another dot's pixel
        const double w = static_cast<double>(g[c]) - cfg_.background_grey;
        m00 += w;
        m10 += w * c;
        m01 += w * r;
      }
    }
    if (!(m00 > 0)) continue;
    (*found)[nfound++] = Eigen::Vector2d(win.x + m10 / m00, win.y + m01 / m00);
  }
  return nfound == n;  // else merged or missing dots
}

namespace {

// Matches blobs to points by nearest projected centre; a blob claimed twice means the matching
// is ambiguous, i.e. the tracker lost a dot.
template <int Cols>
bool match_to_points(const std::array<Eigen::Vector2d, kMaxTargetPoints>& found,
                     const FeaturesOf<Cols>& truth, FeaturesOf<Cols>* measured) {
  const int n = static_cast<int>(truth.cols());
  std::array<bool, kMaxTargetPoints> taken{};
  for (int i = 0; i < n; ++i) {
    int best = -1;
    double best_d = 0;
    for (int j = 0; j < n; ++j) {
      const double d = (found[j] - truth.col(i)).squaredNorm();
      if (best < 0 || d < best_d) best = j, best_d = d;
    }
    if (taken[best]) return false;
    taken[best] = true;
    measured->col(i) = found[best];
  }
  return true;
}

}  // namespace

template <int Cols>
SenseStatus RenderedCamera::measure_points(const Points3Of<Cols>& P, FeaturesOf<Cols>* truth,
                                           FeaturesOf<Cols>* measured) {
  FeaturesOf<Cols> centres;  // the dots' centres in the image (distorted) pixels
  lens_.features(P, truth, &centres);
  *measured = *truth;
  if (!K_.finite()) return SenseStatus::kFeatureLost;
  if (!(P.row(2).array() > 0).all() || !P.allFinite()) return SenseStatus::kFeatureLost;
  if (!project_dots(P, dots_.get())) return SenseStatus::kFeatureLost;
  const cv::Rect win = render_dots(*dots_);
  if (cancelled()) return SenseStatus::kFeatureLost;  // the frame was cut short
  if (cfg_.noise_sigma_grey > 0) add_sensor_noise(image_(win));
  if (cancelled()) return SenseStatus::kFeatureLost;
  if (!detect_dots(win, static_cast<int>(P.cols()), found_.get())) return SenseStatus::kFeatureLost;
  if (!match_to_points(*found_, centres, measured)) return SenseStatus::kFeatureLost;
  lens_.to_given(measured);
  return SenseStatus::kOk;
}

GoalDots RenderedCamera::goal_dots(const Points3N& P, double max_error_px) {
  GoalDots g;
  const int n = static_cast<int>(P.cols());
  // Dots of radius r whose centres are 2r or less apart touch on the target itself.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j)
      if (const double d = (P.col(i) - P.col(j)).norm(); !(d > 2 * cfg_.dot_radius_m)) {
        g.problem = GoalDots::Problem::kOverlap;
        g.point = j;
        g.other_point = i;
        g.spacing_m = d;
        return g;
      }
  if (!K_.finite() || !(P.row(2).array() > 0).all()) {
    g.problem = GoalDots::Problem::kOffImage;
    return g;
  }
  int lost = -1;
  if (!project_dots(P, dots_.get(), &lost)) {
    g.problem = GoalDots::Problem::kOffImage;
    g.point = lost;
    return g;
  }
  FeaturesN truth, measured;
  if (measure(P, &truth, &measured) != SenseStatus::kOk) {
    g.problem = GoalDots::Problem::kNotFound;
    return g;
  }
  for (int i = 0; i < n; ++i)
    if (!((measured.col(i) - truth.col(i)).norm() <= max_error_px)) {
      g.problem = GoalDots::Problem::kNotFound;
      g.point = i;
      return g;
    }
  return g;
}

SenseStatus RenderedCamera::measure(const Points3& P, Features* truth, Features* measured) {
  return measure_points(P, truth, measured);
}
SenseStatus RenderedCamera::measure(const Points3N& P, FeaturesN* truth, FeaturesN* measured) {
  return measure_points(P, truth, measured);
}

}  // namespace vs
