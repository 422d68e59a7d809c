# Gans, Hutchinson & Corke (2003), section 4.8: Rotation of the feature points with differing depth estimation (Figs. 28-31)
name: sec4_8_feature_rotation_depth
description: "Rotation of the feature points with differing depth estimation (Figs. 28-31)"
paper: "4.8"
seed: 2003
task:
  kind: feature_rotation
  magnitudes: {from: 10, to: 80, step: 5}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true, goal, initial]
noise:
  sigma_px: 0.0
  trials: 1
gains: auto
# Findings of section 4.8 (Figs. 29-31). The image error of this task is small for small
# rotations (about 1.2 px at 10 deg: the camera is 0.24 m and 10 deg from the goal but sees
# almost the goal image), so a run can halt after a few iterations far from the goal pose.
expect:
  - id: ibvs_performs_well
    paper: "4.8"
    claim: "there is very little difference in IBVS for the depth estimates and it performs quite well: it succeeds everywhere"
    where: {controller: ibvs}
    outcome: success
  - id: ibvs_hvs_error_about_one
    paper: "4.8.1"
    claim: "IBVS and HVS show little deviation from around one pixel of error for all depth estimates (mean at most 1.5 px)"
    where: {controller: [ibvs, hvs]}
    metric: final_error_px
    mean: {max: 1.5}
  - id: ibvs_goal_fewer_iterations
    paper: "4.8.2"
    claim: "generally IBVS needs fewer iterations with a constant depth (goal depth: mean at most 55, true depth about 58)"
    where: {controller: ibvs, depth: goal}
    metric: iterations
    mean: {max: 55}
  - id: ibvs_initial_fewer_iterations
    paper: "4.8.2"
    claim: "generally IBVS needs fewer iterations with a constant depth (initial depth: mean at most 55)"
    where: {controller: ibvs, depth: initial}
    metric: iterations
    mean: {max: 55}
    status: known_difference
    reason: "vsbench's IBVS needs 58 iterations on average with the initial depth, rising steadily from 27 at 10 deg to 80 at 80 deg: the initial depths are those of the tilted plane (1.4 -/+ 0.1 sin(angle) m per point), which near the goal tilt the interaction matrix the wrong way and slow the last pixel. With the goal depth (also constant) vsbench agrees with the paper."
  - id: ibvs_excursion_grows
    paper: "4.8.3"
    claim: "IBVS's maximum excursion increases exponentially with the rotation of the feature plane (true depth: under 90 px at 10 deg ...)"
    where: {controller: ibvs, depth: true, magnitude: 10}
    metric: max_feature_radius_px
    max: 90
  - id: ibvs_excursion_grows_80
    paper: "4.8.3"
    claim: "(... over 110 px at 80 deg)"
    where: {controller: ibvs, depth: true, magnitude: 80}
    metric: max_feature_radius_px
    min: 110
    status: known_difference
    reason: "vsbench's IBVS excursion with true depth grows linearly and little, from 82 px at 10 deg to 94 px at 80 deg (the goal features are at 79 px), about 1.8 px per 10 deg, not exponentially. With gains tuned from 0.1 m / 10 deg displacements it reached 114 px at 80 deg, also without an exponential rise."
  - id: ibvs_goal_larger_excursion
    paper: "4.8.3"
    claim: "the constant depth methods give IBVS a larger excursion than true depth (goal depth at 80 deg above the 114 px of true depth)"
    where: {controller: ibvs, depth: goal, magnitude: 80}
    metric: max_feature_radius_px
    min: 120
  - id: ibvs_initial_larger_excursion
    paper: "4.8.3"
    claim: "the constant depth methods give IBVS a larger excursion than true depth (initial depth at 80 deg above the 94 px of true depth)"
    where: {controller: ibvs, depth: initial, magnitude: 80}
    metric: max_feature_radius_px
    min: 95
    status: known_difference
    reason: "vsbench: 87 px with the initial depth (goal depth 141 px, true 94 px). The initial depths are the tilted plane's, larger for the far points, which slows exactly the points that move outward."
  - id: 2.5d_true_zeroes_all
    paper: "4.8.1"
    claim: "2.5D zeroes the error for all rotations using absolute depth"
    where: {controller: 2.5d, depth: true}
    outcome: converged
  - id: 2.5d_constant_fails_after_60
    paper: "4.8.1"
    claim: "with a constant depth 2.5D's remaining error increases dramatically after about 60 deg (fails regularly after 60 deg)"
    where: {controller: 2.5d, depth: [goal, initial], magnitude: {from: 65, to: 80}}
    metric: final_error_px
    mean: {min: 10}
    status: known_difference
    reason: "vsbench's 2.5D converges over 10-80 deg in every mode (mean error 0.91 px over 65-80 deg): 1-22 iterations with the goal depth, 1-30 with the initial depth, 1-22 with true depth, excursion at most 92 px. On this task the camera circles the target at 1.4 m, so the reference point's constant depth differs from its true depth only by the tilt of the target, at most 0.1 sin(angle) m (7 % at 80 deg); in eq. 11 the depth only scales the translation, and the rotation (theta u of the homography's R) does not depend on it, so a constant depth slows 2.5D a little and cannot make it fail here. The paper's failures need a 2.5D whose rotation or depth is much further off."
  - id: 2.5d_true_excursion_constant
    paper: "4.8.3"
    claim: "2.5D has a constant maximum excursion when true depth is used (at most 100 px over the range)"
    where: {controller: 2.5d, depth: true}
    metric: max_feature_radius_px
    max: 100
  - id: pcsh_true_around_ten
    paper: "4.8.1"
    claim: "PC&SH reduces the error to around ten pixels (at most 15 px) for all rotations if true depth is used"
    where: {controller: pcsh, depth: true}
    metric: final_error_px
    max: 15
  - id: pcsh_constant_dramatic_at_75
    paper: "4.8.1"
    claim: "PC&SH's error increases dramatically around 70 deg if either constant depth is used (unstable after 70 deg)"
    where: {controller: pcsh, depth: [goal, initial], magnitude: {from: 75, to: 80}}
    metric: final_error_px
    mean: {min: 50}
  - id: pcsh_true_excursion_constant
    paper: "4.8.3"
    claim: "PC&SH keeps a constant maximum excursion for all rotations with true depth (at most 200 px)"
    where: {controller: pcsh, depth: true}
    metric: max_feature_radius_px
    max: 200
    status: known_difference
    reason: "vsbench's PC&SH excursion with true depth grows steadily with the rotation, from 101 px at 10 deg to 143 px at 30, 210 px at 60 and 253 px at 80 deg, rather than staying constant (180 px at most with gains tuned from 0.1 m / 10 deg displacements)."
  - id: pcsh_constant_excursion_spike_80
    paper: "4.8.3"
    claim: "PC&SH's maximum excursion has a spike for both constant depth methods at 80 deg"
    where: {controller: pcsh, depth: [goal, initial], magnitude: 80}
    metric: max_feature_radius_px
    min: 1000
    status: known_difference
    reason: "vsbench: 435 px (goal, the run fails by depth) and 949 px (initial, steady) at 80 deg: a rise, below the paper's spike."
  - id: kd_zeroes_under_35
    paper: "4.8.1"
    claim: "KD reduces the error to around one pixel for rotations of the feature points under 35 deg (at most 2 px)"
    where: {controller: kd, magnitude: {from: 10, to: 30}}
    metric: final_error_px
    max: 2.0
  - id: kd_fails_beyond_40
    paper: "4.8.1"
    claim: "KD fails after 35 deg with true depth and after 40 deg with a constant depth, settling at about 500 px of error (failure due to extremely large camera rotations early on)"
    where: {controller: kd, magnitude: {from: 45, to: 80}}
    metric: final_error_px
    mean: {min: 100}
    status: known_difference
    reason: "vsbench's KD reaches the goal, or a steady error of a few pixels, over 10-80 deg in every mode (mean error 1.1 px over 45-80 deg): with true depth it ends steady at 1.4-3.2 px at 30-45 deg and converges elsewhere, with the goal depth it converges everywhere, with the initial depth it ends steady at 35, 75 and 80 deg (1.3-4.1 px). Not the depths in J_v: with option jv_depth: homography (J_v at d^ rho_i / n^T m*_i) KD also converges or ends steady everywhere but one timeout (initial depth). The paper's 'extremely large camera rotations during the early stages' points at a wrong first-iteration homography decomposition; vsbench's rule (the normal closest to the goal optical axis) picks the true solution on this fronto-parallel target, so the rotation of eq. 13 is right from the first iteration."
