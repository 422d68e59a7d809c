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
expect:
  - id: ibvs_zeroes_30_100
    paper: "4.9.1"
    claim: IBVS consistently zeroes the feature point error
    where: {controller: ibvs, magnitude: {from: 30, to: 100}}
    outcome: converged
    status: known_difference
    reason: "On the simulated arm IBVS with true depth stops at joint 5's limit at 100 deg (camera 0.39 m from the goal), the limit that ends 105-120 deg too (ibvs_completes_120); with goal and initial depth it converges at 100 deg, and every depth mode converges at 30-95 deg."
  - id: ibvs_completes_120
    paper: "4.9.3"
    claim: IBVS always completed, up to 120 deg, close to the kinematic limits
    where: {controller: ibvs, magnitude: {from: 105, to: 120}}
    outcome: converged
    status: known_difference
    reason: >-
      the simulated arm's wrist has less room for the retreat: at 100-120 deg (true depth) and
      105-120 deg (constant depth) the camera's climb of ~0.38 m drives joint 5 to its -100 deg
      limit; a goal configuration with more joint-5 room lets constant depth finish 120 deg but
      not true depth, and makes 45 deg of feature rotation reachable (docs/ARM.md)
  - id: ibvs_retreat_small_at_30
    paper: "4.9.3"
    claim: IBVS's maximum translation grows with the rotation (small at 30 deg)
    where: {controller: ibvs, magnitude: 30}
    metric: max_camera_distance_m
    max: 0.05
  - id: ibvs_retreat_large_at_100
    paper: "4.9.3"
    claim: IBVS's maximum translation grows with the rotation (decimetres at 100 deg)
    where: {controller: ibvs, depth: true, magnitude: 100}
    metric: max_camera_distance_m
    min: 0.3
  - id: ibvs_retreat_half_metre_at_120
    paper: "4.9.3"
    claim: IBVS moves up to a half meter away from the image plane at 120 deg
    where: {controller: ibvs, depth: true, magnitude: 120}
    metric: max_camera_distance_m
    min: 0.4
    max: 0.6
    status: known_difference
    reason: the episode ends at joint 5's limit after 0.36 m of retreat (see ibvs_completes_120)
  - id: kd_zeroes
    paper: "4.9.1"
    claim: KD consistently zeroes the feature point error
    where: {controller: kd}
    outcome: converged
  - id: hvs_25d_within_2px
    paper: "4.9.1"
    claim: HVS and 2.5D reduce the error to within two pixels
    where: {controller: [hvs, 2.5d]}
    metric: final_error_px
    max: 2
  - id: 25d_translation_few_cm
    paper: "4.9.3"
    claim: 2.5D translates only a few centimetres (hand-eye calibration error)
    where: {controller: 2.5d}
    metric: max_camera_distance_m
    max: 0.05
  - id: 25d_several_hundred_iterations
    paper: "4.9.2"
    claim: 2.5D takes the most iterations, generally several hundred
    where: {controller: 2.5d}
    metric: iterations
    mean: {min: 200}
    status: known_difference
    reason: >-
      the paper does not give the experiments' gains; vsbench tunes them by the simulations' rule (each DOF alone in ~30 iterations, section 3.4), so converged episodes take 30-44 iterations; 2.5D's 31-42 iterations are among them and it never stalls near 2 px
  - id: pcsh_works_to_70
    paper: "4.9.1"
    claim: PC&SH fails by losing the feature points only after 70 deg
    where: {controller: pcsh, magnitude: {from: 30, to: 70}}
    outcome: success
    status: known_difference
    reason: >-
      PC&SH loses the dots from 30 deg on: its xy partition (eq. 17) subtracts J_xy^+ J_z r_z
      with J_xy nearly singular for the 5 cm square at 0.6 m (condition ~1e3), and any
      asymmetric error (rendering, calibration, even round-off with a non-zero principal point
      on the kinematic plant) grows ~10x per iteration into large erroneous motions, the
      mechanism section 4.9.1 gives; the paper saw it take over beyond 70 deg
  - id: pcsh_fails_after_70
    paper: "4.9.1"
    claim: PC&SH fails after 70 deg
    where: {controller: pcsh, magnitude: {from: 75, to: 120}}
    outcome: failure
  - id: pcsh_fails_quickly
    paper: "4.9.2"
    claim: PC&SH's failure happens very quickly, within just a few iterations
    where: {controller: pcsh, depth: true, magnitude: {from: 75, to: 120}}
    metric: iterations
    max: 10
    status: known_difference
    reason: the instability grows from round-off-sized errors (see pcsh_works_to_70), so the dots leave the image after 3-64 iterations (4-5 at 30-55 deg), not always in the first one or two
