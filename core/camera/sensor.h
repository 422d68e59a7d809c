// A feature sensor turns the true scene into measured features: the ideal camera projects and
// adds Gaussian pixel noise; the work cell's camera renders an image and finds blob centroids.
#pragma once

#include <cstdint>

#include "camera/features.h"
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
  // Measures the features of points P_cam (camera frame, metres). `truth` receives the exact
  // projection (for metrics), `measured` what the controller sees.
  virtual SenseStatus measure(const Points3& P_cam, Features* truth, Features* measured) = 0;
  virtual const Intrinsics& intrinsics() const = 0;  // the true intrinsics
};

// The paper's simulated camera: exact projection on an infinite image plane plus noise.
class IdealCamera final : public FeatureSensor {
 public:
  IdealCamera(const Intrinsics& K, double sigma_px) : K_(K), sigma_px_(sigma_px), noise_(sigma_px, 0) {}
  void reset(std::uint64_t seed) override { noise_ = PixelNoise(sigma_px_, seed); }
  SenseStatus measure(const Points3& P_cam, Features* truth, Features* measured) override {
    for (int i = 0; i < kNumPoints; ++i) truth->col(i) = K_.project(P_cam.col(i));
    *measured = *truth;
    noise_.apply(*measured);
    return SenseStatus::kOk;
  }
  const Intrinsics& intrinsics() const override { return K_; }

 private:
  Intrinsics K_;
  double sigma_px_;
  PixelNoise noise_;
};

}  // namespace vs
