# Gans, Hutchinson & Corke (2003), section 4.2: Translation along the optical axis with noise (Figs. 10-11)
name: sec4_2_optical_axis_translation_noise
description: "Translation along the optical axis with noise (Figs. 10-11)"
paper: "4.2"
seed: 2003
task:
  kind: optical_axis_translation
  magnitudes: {from: -1.0, to: 1.0, step: 0.1}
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
# Findings of section 4.2 (Figs. 10-11); true depth. Magnitude > 0 is an advance toward the
# target, < 0 a retreat.
expect:
  - id: no_stability_issues
    paper: "4.2"
    claim: "there are no stability issues for translation along the optical axis (every system succeeds without noise)"
    where: {controller: [ibvs, hvs, 2.5d, kd, pcsh], sigma_px: 0}
    outcome: converged
  - id: iterations_grow_with_distance_near
    paper: "4.2.2"
    claim: "for low noise IBVS, HVS, KD and 2.5D show a roughly inverse exponential increase of iterations with the distance from the goal (at most 20 at +-0.1 m ...)"
    where: {controller: [ibvs, hvs, kd, 2.5d], sigma_px: 0, magnitude: [-0.1, 0.1]}
    metric: iterations
    max: 20
  - id: iterations_grow_with_distance_far
    paper: "4.2.2"
    claim: "(... at least 25 at +-1 m)"
    where: {controller: [ibvs, hvs, kd, 2.5d], sigma_px: 0, magnitude: [-1, 1]}
    metric: iterations
    min: 25
  - id: hvs_kd_iterations_symmetric
    paper: "4.2.2"
    claim: "the iterations of HVS and KD are symmetric for positive and negative translations (without noise, +1 m within 20 % of the 36 of -1 m)"
    where: {controller: [hvs, kd], sigma_px: 0, magnitude: 1}
    metric: iterations
    max: 43
  - id: iterations_symmetric
    paper: "4.2.2"
    claim: "(... and those of IBVS: +1 m within 20 % of the 27 of -1 m)"
    where: {controller: ibvs, sigma_px: 0, magnitude: 1}
    metric: iterations
    max: 32
    status: known_difference
    reason: "With true depth IBVS's translational gain scales with the current depth (L^+ ~ Z, so Z_{k+1} - Z* = (Z_k - Z*)(1 - gamma Z_k/Z*)): a camera 0.4 m from the target moves 3.5 times slower than one 2.4 m away, and IBVS needs 43 iterations from +1 m against 27 from -1 m. HVS and KD scale t/d* by d^ = d*, a constant, and are symmetric (37 and 36, above). With a constant depth IBVS is symmetric too (4.6, goal depth: 25.6 and 25.9 iterations on average over the retreats and the advances). The paper does not say which depth its noise sections used; true depth is the reading that reproduces its 4.1 (IBVS's retreat failure at ~165 deg)."
  - id: 2.5d_iterations_symmetric
    paper: "4.2.2"
    claim: "(... and those of 2.5D: +1 m within 20 % of the 32 of -1 m)"
    where: {controller: 2.5d, sigma_px: 0, magnitude: 1}
    metric: iterations
    max: 38
    status: known_difference
    reason: "vsbench's 2.5D needs 40 iterations from +1 m against 32 from -1 m (25 % more). Its depth error is log rho (eq. 8) and its depth estimate the exact d* rho, so the depth converges geometrically in log Z: from +1 m (Z0 = 0.4 m, |log Z0/Z*| = 1.25) it has more than twice as far to go as from -1 m (2.4 m, 0.54). A faithful consequence of eq. 8, which the paper's 'symmetric' does not resolve at this scale."
  - id: pcsh_retreat_slower
    paper: "4.2.2"
    claim: "PC&SH alone is non-symmetric: negative translations (camera retreats) need more iterations (no noise: retreat mean above 31, ...)"
    where: {controller: pcsh, sigma_px: 0, magnitude: {from: -1.0, to: -0.1}}
    metric: iterations
    mean: {min: 31}
  - id: pcsh_advance_faster
    paper: "4.2.2"
    claim: "(... advance mean below 31)"
    where: {controller: pcsh, sigma_px: 0, magnitude: {from: 0.1, to: 1.0}}
    metric: iterations
    mean: {max: 31}
  - id: noise_increases_iterations
    paper: "4.2.2"
    claim: "each of IBVS, HVS, 2.5D and PC&SH needs more iterations as the noise increases (mean at sigma 0.8 above the 27.5 of sigma 0)"
    where: {controller: [ibvs, hvs, 2.5d, pcsh], sigma_px: 0.8}
    metric: iterations
    mean: {min: 30}
  - id: kd_worst_with_noise
    paper: "4.2.2"
    claim: "KD by far suffers the worst increase in iterations with noise, apparently exponential (mean at sigma 0.8 above 2 x IBVS's 50)"
    where: {controller: kd, sigma_px: 0.8}
    metric: iterations
    mean: {min: 100}
    status: known_difference
    reason: "vsbench's KD needs 32 iterations at sigma 0.8 (28 without noise, means over the whole range), fewer than IBVS (50). KD's translation is R d^ t/d* from a 4-point DLT that fits the noisy points exactly, and on this task the translation is large against the noise; the paper's 'translation of the homography is affected by noise worse than the rotation' does not show at 0.8 px on a 79 px target in vsbench. Among vsbench's laws PC&SH is the noise-sensitive one (247 iterations)."
  - id: hvs_least_affected
    paper: "4.2.2"
    claim: "HVS seems the least affected by noise (mean iterations at sigma 0.8 at most IBVS's 50)"
    where: {controller: hvs, sigma_px: 0.8}
    metric: iterations
    mean: {max: 50}
    status: known_difference
    reason: "vsbench's HVS needs 89 iterations at sigma 0.8 (30 of 2100 runs time out; 104 on average from +0.1..+1 m, 81 from -1..-0.1 m), where IBVS needs 50, KD 32 and 2.5D 36, vsbench's least affected. KD's translation is HVS's (d^ t/d* with d^ = d*, eqs. 4 and 12), so the difference is the rotation: HVS takes it from the noisy 4-point homography alone (theta u of R), KD from the image error (eq. 13), and 2.5D, which takes the same theta u, compensates its motion of the reference point in its translation (eq. 11's -J_v^-1 J_w). Near the goal HVS's noisy rotations keep the measured error around the 1 px threshold."
  - id: error_flat_hvs
    paper: "4.2.1"
    claim: "remaining pixel error: HVS shows no real correlation to noise or distance (mean at most 2 px at every noise level)"
    where: {controller: hvs}
    metric: final_error_px
    mean: {max: 2}
