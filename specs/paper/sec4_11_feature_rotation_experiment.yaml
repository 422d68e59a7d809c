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
expect:
  - id: unreachable_at_45
    paper: "4.11"
    claim: 45 deg of feature rotation proved impossible to achieve
    where: {magnitude: 45}
    outcome: unreachable
  - id: hvs_25d_whole_range
    paper: "4.11.1"
    claim: HVS and 2.5D reduce the error for the whole range of motions
    where: {controller: [hvs, 2.5d], magnitude: {from: 5, to: 40}}
    outcome: success
  - id: ibvs_kd_success_to_30
    paper: "4.11.1"
    claim: IBVS and KD are successful up to 30 deg
    where: {controller: [ibvs, kd], magnitude: {from: 5, to: 30}}
    outcome: success
  - id: pcsh_success_to_30
    paper: "4.11.1"
    claim: PC&SH is successful up to 30 deg
    where: {controller: pcsh, magnitude: {from: 5, to: 30}}
    outcome: success
    status: known_difference
    reason: the PC&SH xy-partition instability of sec4_9 (pcsh_works_to_70) loses the dots twice, at 10 deg with the initial depth and at 15 deg with the goal depth
  - id: ibvs_pcsh_joint_limits_beyond_30
    paper: "4.11.1"
    claim: beyond 30 deg IBVS and PC&SH hit the joint limits
    where: {controller: [ibvs, pcsh], magnitude: {from: 35, to: 40}}
    outcome: joint_limit
    status: known_difference
    reason: >-
      IBVS's and PC&SH's initial motions on the simulated arm stay clear of the limits (the goal
      configuration and hand-eye rotation are set so that 40 deg is reachable and 45 is not,
      docs/ARM.md); the paper's arm was closer to its limits at 40 deg
  - id: kd_joint_limit_at_35
    paper: "4.11.1"
    claim: KD hits the joint limits at 35 deg
    where: {controller: kd, magnitude: 35}
    outcome: joint_limit
    status: known_difference
    reason: as ibvs_pcsh_joint_limits_beyond_30
  - id: kd_constant_depth_loses_a_point_at_40
    paper: "4.11.1"
    claim: KD with a constant depth estimate loses a feature point at 40 deg
    where: {controller: kd, depth: [goal, initial], magnitude: 40}
    outcome: feature_lost
    status: known_difference
    reason: KD converges at 40 deg with every depth estimate on the simulated cell (no dot leaves the 640x480 image)
  - id: iterations_150_200
    paper: "4.11.2"
    claim: when successful IBVS, HVS, KD and PC&SH need 150-200 iterations
    where: {controller: [ibvs, hvs, kd, pcsh], magnitude: {from: 10, to: 40}}
    metric: iterations
    min: 150
    max: 200
    status: known_difference
    reason: the paper does not give the experiments' gains; vsbench tunes them by the simulations' rule (each DOF alone in ~30 iterations, section 3.4), so over 10-40 deg the successful episodes of IBVS, HVS and KD take 7-46 iterations (PC&SH 31-91)
