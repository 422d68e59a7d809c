# Gans, Hutchinson & Corke (2003), section 4.7: Rotation about a perpendicular axis with differing depth estimation (Figs. 24-27)
name: sec4_7_camera_y_rotation_depth
description: "Rotation about a perpendicular axis with differing depth estimation (Figs. 24-27)"
paper: "4.7"
seed: 2003
task:
  kind: camera_y_rotation
  magnitudes: {from: 10, to: 80, step: 5}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true, goal, initial]
noise:
  sigma_px: 0.0
  trials: 1
gains: auto
# Findings of section 4.7 (Figs. 24-28), with the task-3 findings of 4.3 that do not depend on
# noise. The features start 204 px (10 deg) to 7549 px (80 deg) from the principal point; the
# failure rules apply from the first iteration on (halt.check_initial: false, docs/SIMULATION.md).
expect:
  - id: ibvs_zeroes_to_30
    paper: "4.7.1"
    claim: "for IBVS there is little difference between the depth estimates up to about 35 deg: all zero the error"
    where: {controller: ibvs, magnitude: {from: 10, to: 30}}
    outcome: converged
  - id: ibvs_true_fails_beyond_35
    paper: "4.7.1"
    claim: "after about 35 deg the error of IBVS with true depth immediately becomes very high (4.3: IBVS fails completely for rotations over 35 deg)"
    where: {controller: ibvs, depth: true, magnitude: {from: 45, to: 80}}
    outcome: failure
    status: known_difference
    reason: "vsbench's IBVS with true depth converges over the whole range 10-80 deg (44-65 iterations, camera translation at most 0.66 m). The law is the textbook one (L(s, Z) of eq. 6 in normalized coordinates, tested against finite differences of the projection) and a pure rotation about y gives features that move along nearly straight lines to the goal, which L^+ follows; no bug was found. The paper gives no mechanism beyond 'unbounded outputs early'; its pixel-unit Jacobian with the sign convention of eq. 6 or gains larger than stated would be candidates that the paper does not let us check."
  - id: ibvs_goal_extends_range
    paper: "4.7.1"
    claim: "a constant (goal) depth lets IBVS perform well for an additional 10 deg (40-45 deg)"
    where: {controller: ibvs, depth: goal, magnitude: [40, 45]}
    outcome: success
  # 4.7.1: 'Using the initial distance as a depth estimate generally results in greater error,
  # particularly for larger rotations': greater than true and goal depth, which converge (below
  # 1 px) at every angle 45-75 deg.
  - id: ibvs_initial_greater_error
    paper: "4.7.1"
    claim: "using the initial distance as the depth estimate gives IBVS greater error, particularly for larger rotations (45-75 deg: above the 1 px below which true and goal depth converge at every angle)"
    where: {controller: ibvs, depth: initial, magnitude: {from: 45, to: 75}}
    metric: final_error_px
    min: 1.0
  - id: ibvs_constant_max_rotation_260
    paper: "4.7.5"
    claim: "with constant depth IBVS's maximum rotation leaps after about 42 deg to a roughly constant value around 260 deg"
    where: {controller: ibvs, depth: [goal, initial], magnitude: {from: 45, to: 75}}
    metric: max_camera_rotation_deg
    mean: {min: 240}
    status: known_difference
    reason: "The metric cannot reach 260 deg: section 3.2 defines it as the angle of the single axis/angle form of the rotation, which lies in [0, 180] deg. vsbench does see the leap, to 80-171 deg from 40 deg on (goal depth), when IBVS turns the camera far round."
  - id: hvs_zeroes_everything
    paper: "4.3"
    claim: "PBVS performs well when a large motion separates the goal from the current position: HVS zeroes the error over the range in every depth mode"
    where: {controller: hvs}
    outcome: converged
  - id: hvs_max_rotation_is_initial_40
    paper: "4.7.5"
    claim: "HVS has no dependence on the depth estimation and its maximum rotation is simply the initial pose (40 deg)"
    where: {controller: hvs, magnitude: 40}
    metric: max_camera_rotation_deg
    min: 39.999
    max: 40.001
  - id: hvs_max_rotation_is_initial_80
    paper: "4.7.5"
    claim: "(... and 80 deg)"
    where: {controller: hvs, magnitude: 80}
    metric: max_camera_rotation_deg
    min: 79.999
    max: 80.001
  - id: hvs_translation_inconsequential
    paper: "4.7.4"
    claim: "HVS's translation is so small as to be inconsequential"
    where: {controller: hvs}
    metric: max_camera_distance_m
    max: 0.01
  - id: hvs_kd_iterations_slow_increase
    paper: "4.7.2"
    claim: "HVS and KD are not affected by the depth estimate; both show a very slowly increasing relationship of iterations with the angle (at most 60 up to 70 deg)"
    where: {controller: [hvs, kd], magnitude: {from: 10, to: 70}}
    metric: iterations
    max: 60
  - id: kd_zeroes_to_70
    paper: "4.3"
    claim: "KD performs very well up to about 75 deg: it zeroes the error up to 70 deg in every depth mode"
    where: {controller: kd, magnitude: {from: 10, to: 70}}
    outcome: converged
  - id: kd_unstable_at_80
    paper: "4.3"
    claim: "after about 75 deg KD becomes unstable"
    where: {controller: kd, magnitude: 80}
    outcome: failure
  - id: kd_no_translation
    paper: "4.3.4"
    claim: "KD shows no translation at all without noise"
    where: {controller: kd}
    metric: max_camera_distance_m
    max: 1.0e-6
  - id: kd_translation_parabola
    paper: "4.7.4"
    claim: "KD's maximum translation follows a parabola in the angle, peaking at about 0.475 m (true depth) before plunging to zero at 35 deg"
    where: {controller: kd, depth: true, magnitude: [20, 25, 30]}
    metric: max_camera_distance_m
    min: 0.2
    status: known_difference
    reason: "The paper contradicts itself: 4.3.4 says that on the same task without noise KD shows no translation at all (checked above and reproduced: KD's translation is -R d^ t of eq. 12 and t = 0 for a pure rotation, the decomposition recovering t = 0 to round-off)."
  - id: 2.5d_stable_over_range
    paper: "4.3"
    claim: "2.5D remains stable as the rotation increases (true depth, whole range)"
    where: {controller: 2.5d, depth: true}
    outcome: success
    status: known_difference
    reason: "vsbench's 2.5D converges up to 70 deg and fails at 75 and 80 deg by feature excursion after one iteration: the features start at 4056 px and 7549 px from the principal point (beyond the 3000 px rule, which the paper cannot have applied to the initial pose) and 2.5D's first step, which translates to keep the reference point on its straight line, moves a point that is still beyond 3000 px. With the rule raised to 1e5 px 2.5D converges at 75 and 80 deg (84 and 88 iterations); the paper does not say how it treated starts beyond its own 3000 px rule."
  - id: 2.5d_goal_fails_sooner
    paper: "4.7"
    claim: "constant depth makes 2.5D fail about 20 deg sooner (goal depth: it fails at 60-70 deg)"
    where: {controller: 2.5d, depth: goal, magnitude: {from: 60, to: 70}}
    outcome: failure
  - id: 2.5d_constant_fails_sooner
    paper: "4.7"
    claim: "(... and with the initial depth)"
    where: {controller: 2.5d, depth: initial, magnitude: {from: 60, to: 70}}
    outcome: failure
    status: known_difference
    reason: "With the initial depth vsbench's 2.5D converges up to 70 deg (131-201 iterations over 60-70 deg) and fails at 75 and 80 deg like the true depth (excursion: those starts lie beyond the 3000 px rule). Its depth estimate is the reference point's initial depth Z0 (the camera turned by the angle at the goal position: 1.4 cos(angle) -/+ 0.1 sin(angle) m, 0.61-0.79 m at 60 deg), which lies below the true depth as the camera turns back to 1.4 m, and so only slows the translation (38-201 iterations over 10-70 deg against 38-80 with true depth); the goal depth Z* = 1.4 m lies above it at the start, about twice the true depth at 60 deg, and the goal-depth runs fail after 1-3 iterations from 55 deg on (above)."
  - id: 2.5d_goal_excursion_spike
    paper: "4.7.3"
    claim: "with goal depth 2.5D's maximum feature excursion has an enormous spike around 50 deg"
    where: {controller: 2.5d, depth: goal, magnitude: 50}
    metric: max_feature_radius_px
    min: 2500
    status: known_difference
    reason: "vsbench's goal-depth 2.5D does rise sharply here: 1131 px at 50 deg against 1081 px (the initial feature radius) with true and initial depth, and from 55 deg on the goal-depth runs fail (excursion at 55-65 deg, 4294-10120 px; depth at 70-80). What vsbench shows is a rise into failure, not a spike that falls back: the runs that would make it come back down are halted by the 3000 px rule."
  - id: 2.5d_true_translation_below_2m
    paper: "4.7.4"
    claim: "with true depth 2.5D's translation becomes irregular after 50 deg but remains below 2 m"
    where: {controller: 2.5d, depth: true}
    metric: max_camera_distance_m
    max: 2.0
  - id: excursion_exponential_10
    paper: "4.7.3"
    claim: "HVS, KD and PC&SH show no variation between depth modes; all experience an exponential increase of the maximum excursion as the rotation increases (about 200 px at 10 deg ...)"
    where: {controller: [hvs, kd, pcsh], magnitude: 10}
    metric: max_feature_radius_px
    max: 250
  - id: excursion_exponential_80
    paper: "4.7.3"
    claim: "(... thousands of pixels at 80 deg)"
    where: {controller: [hvs, kd, pcsh], magnitude: 80}
    metric: max_feature_radius_px
    min: 5000
  - id: pcsh_cannot_zero
    paper: "4.7.1"
    claim: "PC&SH is not able to reduce the error effectively for any rotation (true and initial depth: it stalls at a steady error from 30 deg on)"
    where: {controller: pcsh, depth: [true, initial], magnitude: {from: 30, to: 70}}
    metric: final_error_px
    min: 1.5
    status: known_difference
    reason: "With true depth vsbench's PC&SH converges at 30 and 60 deg (0.91 and 0.97 px) and stalls at 4.7, 4.6 and 3.8 px at 40, 50 and 70 deg; with the initial depth it stalls at 7.7-25 px at every angle 30-70 deg. The true-depth outcome hinges on the badly conditioned xy partition (docs/CONTROLLERS.md), so which angles stall is not a stable number."
  - id: pcsh_goal_cannot_zero
    paper: "4.7.1"
    claim: "PC&SH is not able to reduce the error effectively for any rotation (goal depth)"
    where: {controller: pcsh, depth: goal, magnitude: {from: 30, to: 70}}
    metric: final_error_px
    min: 1.5
    status: known_difference
    reason: "With the goal depth vsbench's PC&SH zeroes the error up to 40 deg and at 55 and 75 deg, and fails at 45-50, 60-70 and 80 deg (depth or excursion). The paper says depth hardly matters for PC&SH here; in vsbench the constant depth changes how the xy partition (eq. 17) shares the motion between vx and wy, which for this small target are nearly parallel columns of J_xy (docs/CONTROLLERS.md)."
  - id: pcsh_iterations_linear
    paper: "4.7.2"
    claim: "PC&SH has a roughly linear increase in iterations with the rotation (true depth: under 40 at 10 deg, over 60 at 70 deg)"
    where: {controller: pcsh, depth: true, magnitude: 10}
    metric: iterations
    max: 40
  - id: pcsh_iterations_linear_70
    paper: "4.7.2"
    claim: "(... over 60 at 70 deg)"
    where: {controller: pcsh, depth: true, magnitude: 70}
    metric: iterations
    min: 60
  - id: pcsh_true_initial_slow_translation
    paper: "4.7.4"
    claim: "with true or initial depth PC&SH's maximum translation is a slow linear increase with the angle (below 1.5 m)"
    where: {controller: pcsh, depth: [true, initial]}
    metric: max_camera_distance_m
    max: 1.5
  - id: pcsh_goal_translation_spike
    paper: "4.7.4"
    claim: "with goal depth PC&SH's translation has a sharp spike up to 12 m between 45 and 50 deg"
    where: {controller: pcsh, depth: goal, magnitude: {from: 45, to: 50}}
    metric: max_camera_distance_m
    mean: {min: 6.0}
    status: known_difference
    reason: "vsbench's goal-depth PC&SH moves 1.5 m at 45 deg and 1.6 m at 50 deg (0.5 m at 40 deg) and fails there by depth, with a camera rotation of 97-106 deg, and moves 2.6-2.9 m at 55-60 deg; the height of such a detour depends on the gains, which the paper does not give."
