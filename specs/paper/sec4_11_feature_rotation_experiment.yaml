# Gans, Hutchinson & Corke (2003), section 4.11: experiment, rotation of the feature points
# with differing depth estimation, on the simulated PUMA 560 work cell (docs/ARM.md; section
# 3.5's set-up, coarse calibration as in sec4_9). The initial poses are the camera poses
# equivalent to rotating the target plane about its y axis; 45 deg is past joint 5's limit.
name: sec4_11_feature_rotation_experiment
description: "Experiment: rotation of the feature points with differing depth estimation"
paper: "4.11"
seed: 2003
plant:
  kind: puma560
  calibration_error:
    hand_eye: {translation_m: [0.004, -0.003, 0.006], theta_u_deg: [0.8, -0.6, 1.0]}
    focal_scale: 1.03
    principal_point_px: [3, -2]
task:
  kind: feature_rotation
  magnitudes: {from: 5, to: 45, step: 5}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true, goal, initial]
noise: {sigma_px: 0, trials: 1}
gains: auto
halt: {converged_on: max, converged_px: 1, steady_px: 0.5, steady_window: 10, max_iterations: 500}
record:
  - {magnitude: [30, 40], depth: true}
