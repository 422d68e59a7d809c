// The work cell's camera (section 3.5): the target points (the paper's four, or N) are dots on a
// black background; each frame renders them into an 8-bit image and the features are the dots'
// centroids found in that image, so quantization, anti-aliasing and sensor noise are real.
//
// Pixel coordinates: u = column, v = row of the image, the centre of the top-left pixel at
// (0, 0) (OpenCV's convention), the same coordinates Intrinsics::project returns. A centred
// principal point of a 640x480 image is therefore (319.5, 239.5).
//
// Rendering: each dot is a disc of radius dot_radius_m in the target plane (the plane through
// the square's corners; for N points their least-squares plane); its rim is sampled in 3-D,
// projected, and filled as an anti-aliased
// polygon with 8 bits of sub-pixel precision (cv::fillPoly, LINE_AA), so tilted dots are the
// right ellipses. Detection: threshold, connected components (8-connected) in the window
// around the dots, and for each component the grey-level-weighted centroid (image moments
// m10/m00, m01/m00 of grey - background) over its bounding box grown by one pixel (the
// anti-aliased rim below the threshold still counts). Components are matched to points by
// nearest projected centre, as a tracker that knows roughly where each dot should be.
//
// kFeatureLost when a dot is behind the camera, when any part of a dot comes within
// border_margin_px of the image edge (its centroid would be cut), or when the dots do not give
// exactly one component per point matched one-to-one (two dots merged, a dot too small to
// segment).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>

#include <Eigen/Core>

#include <opencv2/core.hpp>

#include "camera/sensor.h"

namespace vs {

struct RenderConfig {
  double dot_radius_m = 0.004;   // radius of each dot on the target (8 px at 0.6 m, f=1200 px)
  int rim_vertices = 48;         // polygon vertices of a dot's projected rim
  int supersample = 4;           // each dot drawn S x larger and area-averaged (see .cpp)
  int background_grey = 16;      // grey levels (0..255): black background, white dots, both
  int dot_grey = 240;            // clear of 0/255 so that noise is not clipped
  int threshold_grey = 128;      // segmentation threshold
  double noise_sigma_grey = 0.0; // sensor noise: Gaussian std per pixel, grey levels (0 = off)
  int min_area_px = 3;           // smaller components are ignored (noise specks)
  int border_margin_px = 1;      // see kFeatureLost above
};

// What keeps the rendered camera from imaging a target's dots at the goal (RenderedCamera::
// goal_dots): nothing; two dots that overlap on the target (their points closer than a dot's
// diameter); a dot not seen whole (behind the camera, past the lens' fold radius, or within
// border_margin_px of the image edge); or dots not found one-to-one where their points project
// (merged in the image, or too small to segment).
struct GoalDots {
  enum class Problem { kNone, kOverlap, kOffImage, kNotFound };
  Problem problem = Problem::kNone;
  int point = -1, other_point = -1;  // the point concerned (-1: not one); kOverlap: both
  double spacing_m = 0;              // kOverlap: the two points' distance
};

class RenderedCamera final : public FeatureSensor {
 public:
  // lens: the true lens, with a finite image (width_px, height_px > 0). The dots' rims are
  // drawn through its distortion; the centroids are undistorted when the lens says so.
  RenderedCamera(const Lens& lens, const RenderConfig& cfg = {});
  RenderedCamera(const Intrinsics& K, const RenderConfig& cfg = {})
      : RenderedCamera(Lens(K, Distortion{}, true), cfg) {}

  void reset(std::uint64_t seed) override;
  SenseStatus measure(const Points3& P_cam, Features* truth, Features* measured) override;
  SenseStatus measure(const Points3N& P_cam, FeaturesN* truth, FeaturesN* measured) override;
  const Intrinsics& intrinsics() const override { return K_; }
  const Lens& lens() const override { return lens_; }

  // Whether this camera at the goal images each of the target's points (P_goal: the goal
  // camera's frame, metres) as a dot of its own, found within max_error_px of the point's
  // image; the spec checks a target of its own points on the work cell with it. Renders one
  // frame (with this camera's sensor noise, if any: construct it without for a verdict that
  // does not depend on the seed).
  GoalDots goal_dots(const Points3N& P_goal, double max_error_px = 1.0);

  const cv::Mat& image() const { return image_; }  // the last rendered frame (CV_8UC1)
  const RenderConfig& config() const { return cfg_; }

 private:
  static constexpr int kMaxRimVertices = 256;
  struct Dots {  // each dot's projected rim (pixels) and its box u_lo, u_hi, v_lo, v_hi
    std::array<Eigen::Vector2d, kMaxRimVertices> rim[kMaxTargetPoints];
    Eigen::Vector4d box[kMaxTargetPoints];
    int n = 0;  // dots in use
  };
  using Found = std::array<Eigen::Vector2d, kMaxTargetPoints>;
  template <int Cols>
  SenseStatus measure_points(const Points3Of<Cols>& P_cam, FeaturesOf<Cols>* truth,
                             FeaturesOf<Cols>* measured);
  template <int Cols>
  bool project_dots(const Points3Of<Cols>& P_cam, Dots* dots, int* lost = nullptr) const;
  cv::Rect render_dots(const Dots& dots);
  void add_sensor_noise(cv::Mat roi);
  bool detect_dots(const cv::Rect& window, int n, Found* found_px);

  Lens lens_;
  Intrinsics K_;
  RenderConfig cfg_;
  cv::Mat image_;
  cv::Rect dirty_;  // the part of image_ drawn into by the last frame
  std::unique_ptr<Dots> dots_;  // 256 kB for 64 dots of 256 rim vertices: allocated once
  std::unique_ptr<Found> found_;
  cv::Mat super_, patch_, binary_, labels_, stats_, centroids_;  // reused buffers (no per-frame allocation
                                                  // once the window size has been seen)
  std::mt19937_64 rng_;
};

}  // namespace vs
