// The work cell's camera (docs/ARM.md) as the unit tests use it: 640x480 pixels, f = 1200 px,
// the principal point at the image centre, (319.5, 239.5) in OpenCV's pixel centres.
#pragma once

#include "camera/pinhole.h"

namespace vs::test {

inline Intrinsics experiment_camera() {
  Intrinsics K;
  K.focal_px = 1200.0;
  K.u0_px = 319.5;
  K.v0_px = 239.5;
  K.width_px = 640;
  K.height_px = 480;
  return K;
}

}  // namespace vs::test
