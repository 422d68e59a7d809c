# Gans, Hutchinson & Corke (2003), section 4.9: experiment, rotation about the optical axis with
# differing depth estimation (Figs. 33-35), on the simulated PUMA 560 work cell (docs/ARM.md).
# Set-up of section 3.5 (the puma560 defaults): 5.08 cm square, goal 0.60 m above the plane,
# 640x480 image with the dots rendered and their centroids measured, a coarsely calibrated
# camera (the calibration_error below is what the controllers do not know).
name: sec4_9_optical_axis_rotation_experiment
description: "Experiment: rotation about the optical axis with differing depth estimation (Figs. 33-35)"
paper: "4.9"
seed: 2003
plant:
  kind: puma560
  # Coarse calibration (Tsai; section 3.5): a few mm and about a degree of hand-eye error,
  # 3% focal length error, principal point a few pixels off.
  calibration_error:
    hand_eye: {translation_m: [0.004, -0.003, 0.006], theta_u_deg: [0.8, -0.6, 1.0]}
    focal_scale: 1.03
    principal_point_px: [3, -2]
task:
  kind: optical_axis_rotation
  magnitudes: {from: 30, to: 120, step: 5}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true, goal, initial]
noise: {sigma_px: 0, trials: 1}
gains: auto
halt: {converged_on: max, converged_px: 1, steady_px: 0.5, steady_window: 10, max_iterations: 500}
record:
  - {magnitude: [60, 120], depth: true}
