// A feature sensor turns the true scene into measured features: the ideal camera projects
// through its lens and adds pixel noise; the work cell's camera renders an image and finds blob
// centroids.
#pragma once

#include <atomic>
#include <cstdint>

#include "camera/features.h"
#include "camera/lens.h"
#include "camera/pinhole.h"
#include "camera/pixel_noise.h"

namespace vs {

enum class SenseStatus {
  kOk,
  kFeatureLost,  // a point left the image, went behind the camera, or merged with another
};

class FeatureSensor {
 public:
  virtual ~FeatureSensor() = default;
  // Start of an episode: the noise stream restarts from `seed`.
  virtual void reset(std::uint64_t seed) = 0;
  // Measures the features of points P_cam (camera frame, metres): the paper's four points, or
  // N points at run time (camera/features.h). `truth` receives the exact features (noise-free,
  // as Lens::features gives them; for metrics), `measured` what the controller sees.
  virtual SenseStatus measure(const Points3& P_cam, Features* truth, Features* measured) = 0;
  virtual SenseStatus measure(const Points3N& P_cam, FeaturesN* truth, FeaturesN* measured) = 0;
  virtual const Intrinsics& intrinsics() const = 0;  // the true intrinsics
  virtual const Lens& lens() const = 0;              // the true lens
  // An interrupt flag (null: none) a sensor that computes for long checks inside measure():
  // once it is set, measure() returns kFeatureLost at once (the episode is discarded). The
  // rendered camera's frame may hold 8192 x 8192 pixels.
  void set_cancel(const std::atomic<bool>* cancel) { cancel_ = cancel; }
  // The noise-free features of points P_cam as the controller would get them (the goal image).
  template <int Cols>
  FeaturesOf<Cols> noise_free(const Points3Of<Cols>& P_cam) const {
    FeaturesOf<Cols> f;
    lens().features(P_cam, &f);
    return f;
  }

 protected:
  bool cancelled() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }

 private:
  const std::atomic<bool>* cancel_ = nullptr;
};

// The paper's simulated camera (an exact projection plus noise) through a lens. A point whose
// noise-free image pixel is off a finite image (Lens::on_image), or that lies beyond the
// distortion's fold radius (Lens::in_field), is lost, as a point that left the arm's image.
class IdealCamera final : public FeatureSensor {
 public:
  IdealCamera(const Lens& lens, const NoiseModel& noise)
      : lens_(lens), noise_model_(noise), noise_(noise, 0) {}
  // The paper's camera: no distortion, Gaussian noise of standard deviation sigma_px.
  IdealCamera(const Intrinsics& K, double sigma_px)
      : IdealCamera(Lens(K, Distortion{}, true), gaussian(sigma_px)) {}

  void reset(std::uint64_t seed) override { noise_ = PixelNoise(noise_model_, seed); }
  SenseStatus measure(const Points3& P_cam, Features* truth, Features* measured) override {
    return measure_points(P_cam, truth, measured);
  }
  SenseStatus measure(const Points3N& P_cam, FeaturesN* truth, FeaturesN* measured) override {
    return measure_points(P_cam, truth, measured);
  }
  const Intrinsics& intrinsics() const override { return lens_.intrinsics(); }
  const Lens& lens() const override { return lens_; }

 private:
  template <int Cols>
  SenseStatus measure_points(const Points3Of<Cols>& P_cam, FeaturesOf<Cols>* truth,
                             FeaturesOf<Cols>* measured) {
    if (!lens_.distorted()) return measure_pinhole(P_cam, truth, measured);
    FeaturesOf<Cols> image;
    lens_.features(P_cam, truth, &image);
    for (int i = 0; i < P_cam.cols(); ++i)
      if (!lens_.in_field(P_cam.col(i)) || !lens_.on_image(image.col(i))) {
        *measured = *truth;
        return SenseStatus::kFeatureLost;
      }
    *measured = image;
    noise_.apply(*measured);
    lens_.to_given(measured);
    return SenseStatus::kOk;
  }
  // Without distortion the image pixels are the features (Lens::image_px is the pinhole's
  // projection, every point is in the field and to_given changes nothing): the same numbers as
  // the lens path, projected in place.
  template <int Cols>
  SenseStatus measure_pinhole(const Points3Of<Cols>& P_cam, FeaturesOf<Cols>* truth,
                              FeaturesOf<Cols>* measured) {
    const Intrinsics& K = lens_.intrinsics();
    const int n = static_cast<int>(P_cam.cols());
    truth->resize(2, n);
    for (int i = 0; i < n; ++i) truth->col(i) = K.project(P_cam.col(i));
    *measured = *truth;
    if (K.finite())
      for (int i = 0; i < n; ++i)
        if (!lens_.on_image(truth->col(i))) return SenseStatus::kFeatureLost;
    noise_.apply(*measured);
    return SenseStatus::kOk;
  }
  static NoiseModel gaussian(double sigma_px) {
    NoiseModel m;
    m.sigma_px = sigma_px;
    return m;
  }
  Lens lens_;
  NoiseModel noise_model_;
  PixelNoise noise_;
};

}  // namespace vs
