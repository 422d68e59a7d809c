# Gans, Hutchinson & Corke (2003), section 4.3: Rotation about an axis perpendicular to the optical axis with noise (Figs. 12-15)
name: sec4_3_camera_y_rotation_noise
description: "Rotation about an axis perpendicular to the optical axis with noise (Figs. 12-15)"
paper: "4.3"
seed: 2003
task:
  kind: camera_y_rotation
  magnitudes: {from: 10, to: 80, step: 5}
controllers:
  - ibvs
  - hvs
  - 2.5d
  - kd
  - pcsh
  # The homography laws again on the refined homography (DLT + Levenberg-Marquardt on the
  # symmetric transfer error), side by side with the paper's linear DLT on the same noise draws.
  # On the paper's 4-point target the DLT already interpolates the noisy points, so refined
  # returns the DLT result (docs/CONTROLLERS.md): every episode of a variant ends as the law's
  # (same outcome and iterations; the metrics agree to about 1e-12 relative).
  - {name: hvs_refined, law: hvs, options: {homography: refined}}
  - {name: 2.5d_refined, law: 2.5d, options: {homography: refined}}
  - {name: kd_refined, law: kd, options: {homography: refined}}
depth: [true]
noise:
  sigma_px: {from: 0.0, to: 0.8, step: 0.1}
  trials: 100
gains: auto
# Findings of section 4.3 (Figs. 12-15); true depth. The features start 204 px (10 deg) to
# 7549 px (80 deg) from the principal point; the failure rules apply from iteration 1.
expect:
  - id: ibvs_fails_over_35
    paper: "4.3.1"
    claim: "IBVS zeroes the error until about 35 deg, after which it fails (unbounded outputs early in servoing)"
    where: {controller: ibvs, magnitude: {from: 45, to: 80}}
    success_rate: {max: 0.5}
    status: known_difference
    reason: "vsbench's IBVS succeeds over the whole range at every noise level (98-100 % per cell); see sec4_7 ibvs_true_fails_beyond_35 for why no bug was found."
  - id: ibvs_150_iterations_small_rotation
    paper: "4.3.2"
    claim: "IBVS starts at about 150 iterations for most noise levels even for small rotation (10 deg: mean at least 100)"
    where: {controller: ibvs, magnitude: 10}
    metric: iterations
    mean: {min: 100}
    status: known_difference
    reason: "Contradicts the paper's own gain rule (3.4: each DOF zeroes its error in about 30 iterations): a 10 deg rotation about y is a single-DOF-like start, and vsbench's auto-tuned IBVS needs 24 iterations without noise, 25 at sigma 0.4 and 41 at sigma 0.8 (28 over all noise levels)."
  - id: hvs_converges_without_noise
    paper: "4.3"
    claim: "HVS performs well for large motions: no relation of its error to the angle (it zeroes the error over the range without noise)"
    where: {controller: hvs, sigma_px: 0}
    outcome: converged
  - id: hvs_iterations_increase_smoothly
    paper: "4.3.2"
    claim: "HVS's iterations increase smoothly with the rotation and slightly with noise (no noise: at most 25 at 10 deg, ...)"
    where: {controller: hvs, sigma_px: 0, magnitude: 10}
    metric: iterations
    max: 25
  - id: hvs_iterations_increase_80
    paper: "4.3.2"
    claim: "(... at least 30 at 80 deg)"
    where: {controller: hvs, sigma_px: 0, magnitude: 80}
    metric: iterations
    min: 30
  - id: 2.5d_zeroes_to_50
    paper: "4.3.1"
    claim: "2.5D zeroes the error up to 50 deg"
    where: {controller: 2.5d, magnitude: {from: 10, to: 50}}
    success_rate: {min: 0.97}
  - id: 2.5d_error_under_6_beyond_50
    paper: "4.3.1"
    claim: "after 50 deg 2.5D's error increases with the rotation, but it still performs well: the greatest error is under six pixels"
    where: {controller: 2.5d, magnitude: {from: 55, to: 80}}
    metric: final_error_px
    mean: {max: 6}
    status: known_difference
    reason: "vsbench's 2.5D fails at 75 and 80 deg by feature excursion after its first iteration (starts at 4056 and 7549 px, beyond the 3000 px rule); over 55-70 deg its mean error is 0.85 px at the halt, as the paper says. See sec4_7 2.5d_stable_over_range."
  - id: kd_zeroes_to_70
    paper: "4.3.1"
    claim: "KD zeroes the error for the longest range, up to almost 75 deg, with no visible correlation with noise"
    where: {controller: kd, magnitude: {from: 10, to: 70}}
    success_rate: {min: 0.98}
  - id: kd_unstable_beyond_75
    paper: "4.3.1"
    claim: "after about 75 deg KD becomes extremely unstable, and the unbounded output occurs very early"
    where: {controller: kd, magnitude: 80}
    outcome: excursion
  - id: kd_no_translation_without_noise
    paper: "4.3.4"
    claim: "KD shows no translation at all for minimal noise ..."
    where: {controller: kd, sigma_px: 0}
    metric: max_camera_distance_m
    max: 1.0e-6
  # Fig. 15 plots the 'Average maximum camera translation' over the trials: the bound is on the mean.
  - id: kd_translation_linear_in_noise
    paper: "4.3.4"
    claim: "(... and a small, linear increase in translation as noise increases: averaged over the trials, as Fig. 15 plots it, at most 0.2 m at sigma 0.8)"
    where: {controller: kd, sigma_px: 0.8}
    metric: max_camera_distance_m
    mean: {max: 0.2}
  - id: pcsh_stable_whole_range
    paper: "4.3.1"
    claim: "PC&SH shows good stability, with no unbounded outputs for the entire range of rotations and noise levels"
    where: {controller: pcsh}
    outcome: [converged, steady, timeout]
    status: known_difference
    reason: "vsbench's PC&SH fails at 75 and 80 deg by excursion after one iteration (it starts beyond the 3000 px rule and its first step moves a point further); up to 70 deg it has no unbounded output at any noise level, as the paper says."
  # 4.3.1: 'a generally higher pixel error even for lower rotations when other systems could
  # successfully zero the error': 'generally' is read as the mean over the angles, not every angle.
  - id: pcsh_higher_error
    paper: "4.3.1"
    claim: "PC&SH's stability is at the price of a generally higher pixel error even for lower rotations (no noise, 30-70 deg: a mean error over 1.5 px, where the other laws converge below 1 px)"
    where: {controller: pcsh, sigma_px: 0, magnitude: {from: 30, to: 70}}
    metric: final_error_px
    mean: {min: 1.5}
  - id: excursion_initial_positions_10
    paper: "4.3.3"
    claim: "HVS, KD, 2.5D and PC&SH have flat excursions up to about 40 deg that then increase exponentially with the angle, with no dependence on noise: the initial feature positions (under 250 px at 10 deg ...)"
    where: {controller: [hvs, kd, 2.5d, pcsh], magnitude: 10}
    metric: max_feature_radius_px
    mean: {max: 250}
  - id: excursion_initial_positions_80
    paper: "4.3.3"
    claim: "(... over 5000 px at 80 deg)"
    where: {controller: [hvs, kd, 2.5d, pcsh], magnitude: 80}
    metric: max_feature_radius_px
    min: 5000
