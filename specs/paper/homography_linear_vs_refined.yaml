# The homography study: how well the linear DLT, the Ceres-refined DLT and OpenCV recover the
# camera motion from the four noisy points of the paper's target (sections 2.1, 3.3: "the
# major drawback to linear methods is that they are susceptible to noise"), against ground
# truth, over the general-motion task (feature rotation) and the noise grid of section 4.
name: homography_linear_vs_refined
description: Linear vs Ceres-refined vs OpenCV homographies against ground truth
paper: "2.1"
study: homography
seed: 2003
task:
  kind: feature_rotation
  magnitudes: {from: 10, to: 80, step: 10}
noise:
  sigma_px: {from: 0.0, to: 0.8, step: 0.2}
  trials: 100
