# Gans, Hutchinson & Corke (2003), section 4.10: experiment, translation along the optical axis
# with differing depth estimation (Figs. 36-38), on the simulated PUMA 560 work cell
# (docs/ARM.md; section 3.5's set-up, coarse calibration as in sec4_9).
name: sec4_10_optical_axis_translation_experiment
description: "Experiment: translation along the optical axis with differing depth estimation (Figs. 36-38)"
paper: "4.10"
seed: 2003
plant:
  kind: puma560
  calibration_error:
    hand_eye: {translation_m: [0.004, -0.003, 0.006], theta_u_deg: [0.8, -0.6, 1.0]}
    focal_scale: 1.03
    principal_point_px: [3, -2]
task:
  kind: optical_axis_translation
  magnitudes: {from: -0.10, to: 0.10, step: 0.02}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true, goal, initial]
noise: {sigma_px: 0, trials: 1}
gains: auto
halt: {converged_on: max, converged_px: 1, steady_px: 0.5, steady_window: 10, max_iterations: 500}
record:
  - {magnitude: [-0.1, 0.1], depth: true}
