// The camera's lens: pinhole intrinsics plus Brown-Conrady distortion, as OpenCV's
// projectPoints models it (radial k1, k2, k3 and tangential p1, p2 on normalized coordinates):
//   r^2 = x^2 + y^2
//   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
//   u = f x_d + u0,  v = f y_d + v0
// The paper's camera has none (section 3.4): all coefficients zero, and then every function
// here is the pinhole's, computed exactly as Intrinsics::project computes it.
//
// Image pixels vs. the features controllers get: the sensor sees the distorted (image) pixels;
// with `undistort` the features handed on are those pixels undistorted (cv::undistortPoints
// with the true intrinsics and coefficients: the lens calibration is taken as exact, and
// plant.calibration_error models only the pinhole intrinsics the controllers believe), so
// noise-free they are the pinhole projection. Without it the controllers get the image pixels
// as they are, and the distortion is an unmodelled error of the camera.
#pragma once

#include <limits>

#include <Eigen/Core>

#include "camera/features.h"
#include "camera/pinhole.h"

namespace vs {

struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  // OpenCV's order; dimensionless
  bool any() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }
};

class Lens {
 public:
  Lens() = default;
  Lens(const Intrinsics& K, const Distortion& d, bool undistort);

  const Intrinsics& intrinsics() const { return K_; }
  const Distortion& distortion() const { return d_; }
  bool distorted() const { return d_.any(); }
  bool undistorts() const { return undistort_; }

  // Image pixels of camera-frame points (metres, z > 0), one column each (cv::projectPoints).
  void image_px(const Eigen::Ref<const Eigen::Matrix3Xd>& P_cam, Eigen::Ref<Eigen::Matrix2Xd> px) const;
  // Image pixels to the pixels of the ideal pinhole camera (cv::undistortPoints, iterated to
  // 1e-12 in normalized coordinates), in place.
  void undistort_px(Eigen::Ref<Eigen::Matrix2Xd> px) const;

  // The features a noise-free measurement gives controllers: the image pixels, or with
  // `undistort` the pinhole projection. `image` (optional) receives the image pixels. Any
  // number of points (camera/features.h).
  template <int Cols>
  void features(const Points3Of<Cols>& P_cam, FeaturesOf<Cols>* given,
                FeaturesOf<Cols>* image = nullptr) const {
    const int n = static_cast<int>(P_cam.cols());
    FeaturesOf<Cols> img(2, n);
    image_px(P_cam, img);
    if (image) *image = img;
    if (distorted() && undistort_) {
      given->resize(2, n);
      for (int i = 0; i < n; ++i) given->col(i) = K_.project(P_cam.col(i));
    } else {
      *given = img;
    }
  }
  // Measured image pixels to the features controllers get (undistorted when the lens says so).
  template <int Cols>
  void to_given(FeaturesOf<Cols>* px) const {
    if (distorted() && undistort_) undistort_px(*px);
  }

  // The point (camera frame, z > 0) lies inside the radius where the radial distortion folds
  // over (d r_d / d r <= 0 in normalized coordinates): beyond it a point has no image (the
  // model, fitted over the image, maps it back inside). Always true without distortion.
  bool in_field(const Eigen::Vector3d& P_cam) const {
    return !distorted() || P_cam.x() * P_cam.x() + P_cam.y() * P_cam.y() <
                               fold_radius_ * fold_radius_ * P_cam.z() * P_cam.z();
  }
  double fold_radius() const { return fold_radius_; }  // normalized; infinity when none

  // The pixel is on the finite image: pixel centres 0..W-1, each pixel 1 px wide, so the image
  // covers [-0.5, W - 0.5) x [-0.5, H - 0.5). Always true for the infinite image plane.
  bool on_image(const Eigen::Vector2d& px) const {
    if (!K_.finite()) return true;
    return px.x() >= -0.5 && px.x() < K_.width_px - 0.5 && px.y() >= -0.5 &&
           px.y() < K_.height_px - 0.5;
  }

 private:
  Intrinsics K_;
  Distortion d_;
  bool undistort_ = true;
  double fold_radius_ = std::numeric_limits<double>::infinity();
};

// The normalized radius r > 0 where d/dr [r (1 + k1 r^2 + k2 r^4 + k3 r^6)] first reaches 0
// (scanned in steps of 1e-4 up to r = 10, i.e. 84 deg off the axis; beyond, the derivative's
// root solved exactly, so that a wide-angle image's corners are covered); infinity when it
// does not.
double fold_radius(const Distortion& d);
// r (1 + k1 r^2 + k2 r^4 + k3 r^6): the distorted radius of normalized radius r.
double distorted_radius(const Distortion& d, double r);

}  // namespace vs
