# The homography study on 8 points (a circle of radius 0.1 m): with more than four points the
# linear DLT minimizes an algebraic error, not the image error, and no longer passes through the
# noisy points, so the Ceres refinement of the symmetric transfer error has something to do.
# Same poses (the general-motion task, feature rotation), noise grid and seed as
# specs/paper/homography_linear_vs_refined.yaml on the paper's square. docs/CONTROLLERS.md
# (homography study) has the numbers.
name: homography_8_points
description: Linear vs Ceres-refined vs OpenCV homographies on a circle of 8 points
study: homography
seed: 2003
target:
  circle: {radius_m: 0.1, n: 8}
task:
  kind: feature_rotation
  magnitudes: {from: 10, to: 80, step: 10}
noise:
  sigma_px: {from: 0.0, to: 0.8, step: 0.2}
  trials: 100
