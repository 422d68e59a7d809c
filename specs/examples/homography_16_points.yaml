# The homography study on 16 points (a 4 x 4 grid on the paper's 0.2 m square): with more than
# four points the linear DLT minimizes an algebraic error, not the image error, and no longer
# passes through the noisy points, so the Ceres refinement of the symmetric transfer error has
# something to do.
# Same poses (the general-motion task, feature rotation), noise grid and seed as
# specs/paper/homography_linear_vs_refined.yaml on the paper's square. docs/CONTROLLERS.md
# (homography study) has the numbers.
name: homography_16_points
description: Linear vs Ceres-refined vs OpenCV homographies on a 4 x 4 grid of 16 points
study: homography
seed: 2003
target:
  square: {half_size_m: 0.1, n_per_side: 4}
task:
  kind: feature_rotation
  magnitudes: {from: 10, to: 80, step: 10}
noise:
  sigma_px: {from: 0.0, to: 0.8, step: 0.2}
  trials: 100
