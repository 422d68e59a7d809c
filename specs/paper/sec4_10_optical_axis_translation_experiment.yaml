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
expect:
  - id: ibvs_hvs_kd_zero
    paper: "4.10.1"
    claim: IBVS, HVS and KD reduce the error below one pixel with any depth estimate
    where: {controller: [ibvs, hvs, kd]}
    outcome: converged
  - id: 25d_constant_depth_within_2px
    paper: "4.10.1"
    claim: 2.5D with a constant depth estimate reaches a steady error below two pixels
    where: {controller: 2.5d, depth: [goal, initial]}
    metric: final_error_px
    max: 2
  - id: max_translation_is_the_initial_offset
    paper: "4.10"
    claim: the maximum translation from the goal was the initial offset
    where: {controller: [ibvs, hvs, 2.5d, kd], magnitude: [-0.1, 0.1]}
    metric: max_camera_distance_m
    min: 0.0999
    max: 0.105
  - id: little_rotation
    paper: "4.10.2"
    claim: IBVS, HVS, 2.5D and KD show very little camera rotation
    where: {controller: [ibvs, hvs, 2.5d, kd]}
    metric: max_camera_rotation_deg
    max: 2
  - id: pcsh_large_rotation_far
    paper: "4.10.2"
    claim: PC&SH undergoes large rotations when the initial pose is far from the image
    where: {controller: pcsh, depth: true, magnitude: -0.1}
    metric: max_camera_rotation_deg
    min: 10
  - id: pcsh_zeroes_below_5cm
    paper: "4.10.1"
    claim: PC&SH zeroes the error for motions below 5 cm
    where: {controller: pcsh, magnitude: {from: -0.04, to: 0.04}}
    outcome: converged
    status: known_difference
    reason: >-
      the PC&SH xy-partition instability of sec4_9 (pcsh_works_to_70): at -4 cm every depth mode
      loses the dots, at -2 cm the constant-depth runs roll into joint limits, and at +4 cm the
      goal-depth run loses the dots
