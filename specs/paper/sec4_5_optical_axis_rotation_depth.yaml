# Gans, Hutchinson & Corke (2003), section 4.5: Rotation about the optical axis with differing depth estimation (Figs. 19-21)
name: sec4_5_optical_axis_rotation_depth
description: "Rotation about the optical axis with differing depth estimation (Figs. 19-21)"
paper: "4.5"
seed: 2003
task:
  kind: optical_axis_rotation
  magnitudes: {from: 30, to: 210, step: 5}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true, goal, initial]
noise:
  sigma_px: 0.0
  trials: 1
gains: auto
# Findings of section 4.5 (Figs. 19-21). "Zeroes the error" = outcome converged (mean error
# below 1 px); a steady state at a large error counts as success under the halting rule, so the
# paper's "fails" is checked on the remaining error where a run can end steady.
expect:
  - id: ibvs_true_zeroes_to_165
    paper: "4.5.1"
    claim: "with true depth IBVS zeroes the error up to 165 deg and fails after 165 deg"
    where: {controller: ibvs, depth: true, magnitude: {from: 30, to: 165}}
    outcome: converged
    status: known_difference
    reason: "vsbench's IBVS with true depth converges up to 160 deg (retreat 7.8 m) and fails at 165 deg by the 10 m retreat rule (10.2 m). The paper's own 4.1.4 places the failure there: 'At about 165 deg the camera retreat exceeds 10 m from the goal, and visual servoing is halted'; 4.5.1's 'fails after 165 deg' is the same boundary within one grid step of a retreat that grows about 30 % per 5 deg."
  - id: ibvs_true_fails_175_185
    paper: "4.5.1"
    claim: "with true depth IBVS fails after 165 deg (camera retreat beyond 10 m)"
    where: {controller: ibvs, depth: true, magnitude: {from: 175, to: 185}}
    outcome: retreat
  - id: ibvs_true_fails_at_170
    paper: "4.5.1"
    claim: "with true depth IBVS fails after 165 deg (so also at 170 deg)"
    where: {controller: ibvs, depth: true, magnitude: [170, 190]}
    outcome: failure
  - id: ibvs_constant_zeroes_all_but_180
    paper: "4.5.1"
    claim: "if either constant depth is used, IBVS zeroes the error for all rotations but 180 deg"
    where: {controller: ibvs, depth: [goal, initial], magnitude: [30, 60, 90, 120, 150, 165, 170, 175, 185, 190, 195, 200, 205, 210]}
    outcome: converged
  - id: ibvs_constant_fails_at_180
    paper: "4.5.1"
    claim: "with a constant depth IBVS still fails at 180 deg"
    where: {controller: ibvs, depth: [goal, initial], magnitude: 180}
    outcome: failure
  - id: hvs_zeroes_everything
    paper: "4.5.1"
    claim: "HVS zeroes the error over the entire range in every depth mode"
    where: {controller: hvs}
    outcome: converged
  - id: pcsh_zeroes_everything
    paper: "4.5.1"
    claim: "PC&SH zeroes the error over the entire range in every depth mode"
    where: {controller: pcsh}
    outcome: converged
  - id: 2.5d_zeroes_everything
    paper: "4.5.1"
    claim: "2.5D effectively zeroes the error for all depth estimation methods"
    where: {controller: 2.5d}
    outcome: converged
  - id: 2.5d_fails_at_180
    paper: "4.5"
    claim: "KD and 2.5D can zero the error for all rotations but 180 deg (2.5D at 180 deg)"
    where: {controller: 2.5d, magnitude: 180}
    metric: final_error_px
    min: 1.0
    status: known_difference
    reason: "The paper contradicts itself: the introduction of 4.5 says 2.5D fails at 180 deg, 4.5.1 says it zeroes the error for all depth modes (checked above, reproduced). vsbench's 2.5D converges at 180 deg: theta-u of a 180 deg rotation is well defined (pi about z, the sign chosen by the decomposition) and the reference point's error is a straight line through the centre, which 2.5D follows."
  - id: kd_zeroes_away_from_180
    paper: "4.5.1"
    claim: "KD zeroes the error for every rotation except 180 deg, in every depth mode"
    where: {controller: kd, magnitude: [30, 60, 90, 120, 150, 165, 170, 175, 185, 190, 195, 200, 205, 210]}
    outcome: converged
  - id: kd_fails_at_180
    paper: "4.5.1"
    claim: "KD fails for rotations of 180 deg (the error is not reduced)"
    where: {controller: kd, magnitude: 180}
    metric: final_error_px
    min: 50
  - id: ibvs_constant_more_iterations_150
    paper: "4.5.2"
    claim: "a constant depth estimate makes IBVS need more iterations (at 150 deg: more than with true depth, 39)"
    where: {controller: ibvs, depth: [goal, initial], magnitude: 150}
    metric: iterations
    min: 40
  - id: iterations_grow_with_angle_30
    paper: "4.5.2"
    claim: "all systems show a nonlinear increase in iterations with the rotation angle (few at 30 deg: at most 30 ...)"
    where: {magnitude: 30}
    metric: iterations
    max: 30
  - id: iterations_grow_with_angle_150
    paper: "4.5.2"
    claim: "(... at least 35 at 150 deg)"
    where: {magnitude: 150}
    metric: iterations
    min: 35
  - id: ibvs_retreat_grows
    paper: "4.5.2"
    claim: "IBVS's camera translation grows exponentially with the rotation (metres at 150 deg)"
    where: {controller: ibvs, magnitude: 150}
    metric: max_camera_distance_m
    min: 1.5
  - id: ibvs_constant_restrains_retreat
    paper: "4.5.2"
    claim: "a constant depth slows the growth of IBVS's camera translation (at 170 deg under 5 m, where true depth is halted by the 10 m retreat rule)"
    where: {controller: ibvs, depth: [goal, initial], magnitude: 170}
    metric: max_camera_distance_m
    max: 5.0
  - id: hvs_kd_pcsh_no_motion
    paper: "4.5.2"
    claim: "HVS, KD and PC&SH experience zero camera translation for all amounts of rotation"
    where: {controller: [hvs, kd, pcsh]}
    metric: max_camera_distance_m
    max: 1.0e-6
  - id: 2.5d_translation_linear_small
    paper: "4.5.2"
    claim: "2.5D's translation increases about linearly with the rotation (small at 30 deg)"
    where: {controller: 2.5d, magnitude: 30}
    metric: max_camera_distance_m
    max: 0.05
  - id: 2.5d_translation_0225_at_180
    paper: "4.5.2"
    claim: "2.5D's translation reaches a maximum of about 0.225 m at 180 deg"
    where: {controller: 2.5d, magnitude: 180}
    metric: max_camera_distance_m
    min: 0.2
    max: 0.25
    status: known_difference
    reason: "vsbench measures 0.162 m at 180 deg. The path of 2.5D's translation depends on the reference point (the paper does not say which; vsbench uses a corner, 0.141 m from the axis) and on the ratio of the Tx/Ty and wz gains (not given). 0.225 is close to 0.162 x sqrt(2) = 0.229, which is what a corner 0.2 m off the axis or a per-axis (|tx|+|ty|) measure of the diagonal path would give; neither is what the paper describes."
  - id: 2.5d_in_plane_far_less_than_ibvs
    paper: "4.5.2"
    claim: "2.5D's translation (in the xy plane) is far less than IBVS's retreat (below 0.25 m over the whole range)"
    where: {controller: 2.5d}
    metric: max_camera_distance_m
    max: 0.25
  - id: 2.5d_constant_more_translation
    paper: "4.5.2"
    claim: "constant depth estimates give 2.5D a larger translation at lower rotations than true depth (at 90 deg more than the 0.053 m of true depth)"
    where: {controller: 2.5d, depth: [goal, initial], magnitude: 90}
    metric: max_camera_distance_m
    min: 0.06
    status: known_difference
    reason: "On task 1 the camera stays at the goal distance, so the reference point's depth now, at the goal and at the start are all 1.4 m: the true mode's d* rho (rho = 1) and the constant modes' Z* and Z0 (docs/SIMULATION.md, Depth estimates) are the same number, and vsbench's three 2.5D runs are identical (0.053 m at 90 deg, 0.162 m at 180). The paper's difference implies a 2.5D whose depth differs between the modes even for a pure optical-axis rotation, which no reading of eq. 11 with these modes gives."
