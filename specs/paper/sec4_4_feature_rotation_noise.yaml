# Gans, Hutchinson & Corke (2003), section 4.4: Rotation of the feature points with noise (Figs. 16-18)
name: sec4_4_feature_rotation_noise
description: "Rotation of the feature points with noise (Figs. 16-18)"
paper: "4.4"
seed: 2003
task:
  kind: feature_rotation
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
# Findings of section 4.4 (Figs. 16-18); true depth.
expect:
  - id: ibvs_reduces_error_everywhere
    paper: "4.4.1"
    claim: "IBVS greatly reduces the error for the entire range of motions and all noise levels"
    where: {controller: ibvs}
    success_rate: {min: 0.98}
  - id: ibvs_error_below_04
    paper: "4.4.1"
    claim: "IBVS's remaining error increases with noise, but the highest value is still below 0.4 px"
    where: {controller: ibvs}
    metric: final_error_px
    mean: {max: 0.4}
    status: known_difference
    reason: "Impossible under the halting rule the paper states (3.2): servoing stops at the first iteration whose mean error is below 1 px, and with gains that zero a DOF in ~30 iterations the error falls by ~10 % per iteration, so the error at the halt is ~0.8-1 px (vsbench: 0.81 px mean). A 0.4 px error means the paper kept servoing below 1 px."
  - id: hvs_error_above_one
    paper: "4.4.1"
    claim: "HVS has a remaining error slightly above 1 px even without noise"
    where: {controller: hvs, sigma_px: 0}
    metric: final_error_px
    mean: {min: 1.0}
    status: known_difference
    reason: "vsbench's HVS converges (error below 1 px) at every angle without noise (0.93 px mean at the halt). An error slightly above 1 px would be a steady state that the paper's HVS reached; vsbench's straight-line PBVS has no such stall on this task."
  - id: hvs_error_grows_with_noise
    paper: "4.4.1"
    claim: "HVS's remaining error increases slightly, linearly, with noise (mean at sigma 0.8 above 1 px)"
    where: {controller: hvs, sigma_px: 0.8}
    metric: final_error_px
    mean: {min: 1.0}
    status: known_difference
    reason: "vsbench's HVS error at the halt does not grow with noise: mean 0.93 px at sigma 0, 0.81 at 0.2 and 0.4, 0.84 at 0.6, 0.88 at 0.8 (17 of 1500 runs at sigma 0.8 time out, the rest converge). A converged run stops at the first mean error below 1 px whatever the noise (see hvs_error_above_one), so the mean can only grow through runs that never converge; with gains tuned from 0.1 m / 10 deg more of them timed out and the mean at sigma 0.8 was 1.25 px."
  - id: kd_reduces_to_40
    paper: "4.4.1"
    claim: "KD greatly reduces the error up to 40 deg"
    where: {controller: kd, magnitude: {from: 10, to: 40}}
    success_rate: {min: 0.98}
  - id: kd_unbounded_beyond_40
    paper: "4.4.1"
    claim: "beyond 40 deg KD's remaining error is extremely high and irregular, indicating unbounded outputs"
    where: {controller: kd, magnitude: {from: 45, to: 80}}
    metric: final_error_px
    mean: {min: 100}
    status: known_difference
    reason: "vsbench's KD zeroes the error over 10-80 deg at every noise level; see sec4_8 kd_fails_beyond_40 for the variants tried and the likely cause in the paper (a wrong first-iteration decomposition)."
  - id: 2.5d_like_ibvs
    paper: "4.4.1"
    claim: "2.5D is very similar to IBVS: it greatly reduces the error everywhere ..."
    where: {controller: 2.5d}
    success_rate: {min: 0.98}
  - id: 2.5d_error_below_06
    paper: "4.4.1"
    claim: "(... the greatest error is below 0.6 px)"
    where: {controller: 2.5d}
    metric: final_error_px
    mean: {max: 0.6}
    status: known_difference
    reason: "Impossible under the stated halting rule, as for IBVS above (vsbench: 0.86 px mean at the halt)."
  - id: pcsh_error_grows_with_rotation_10
    paper: "4.4.1"
    claim: "PC&SH has a strong positive correlation of the error with the feature rotation, as the polygon is altered (no noise: converged at 10 deg ...)"
    where: {controller: pcsh, sigma_px: 0, magnitude: 10}
    metric: final_error_px
    max: 1.0
  - id: pcsh_error_grows_with_rotation_80
    paper: "4.4.1"
    claim: "(... a steady error above 1.5 px at 80 deg)"
    where: {controller: pcsh, sigma_px: 0, magnitude: 80}
    metric: final_error_px
    min: 1.5
    status: known_difference
    reason: "Without noise vsbench's PC&SH converges at 10-30 deg (0.92-0.99 px), stalls at a steady 4.7-4.8 px at 40-70 deg and converges again at 80 deg (0.93 px): the error grows with the rotation up to 70 deg but not at 80 deg. Its outcome on these starts hinges on the badly conditioned xy partition (docs/CONTROLLERS.md), so where it stalls is not a stable number."
  - id: pcsh_error_falls_with_noise
    paper: "4.4.1"
    claim: "PC&SH's error has a slight negative correlation with noise: with more noise it keeps servoing and reduces the error further (mean at sigma 0.8 at most the 2.4 px of sigma 0)"
    where: {controller: pcsh, sigma_px: 0.8}
    metric: final_error_px
    mean: {max: 2.4}
    status: known_difference
    reason: "vsbench's PC&SH ends at 21 px on average at sigma 0.8 (2.4 px without noise): it does keep servoing (1321 of 1500 runs reach the 300-iteration timeout) but the noise amplified by its badly conditioned xy partition keeps the error up. The paper's explanation (Fig. 17) needs a PC&SH whose noisy runs drift slowly toward the goal."
  - id: pcsh_iterations_grow
    paper: "4.4.2"
    claim: "PC&SH has a fairly strong positive dependence of iterations on both the motion and the noise (sigma 0.8: mean above 200)"
    where: {controller: pcsh, sigma_px: 0.8}
    metric: iterations
    mean: {min: 200}
  - id: hvs_more_iterations_at_high_noise
    paper: "4.4.2"
    claim: "at higher noise levels HVS requires more iterations than IBVS, 2.5D and KD (mean at sigma 0.8 above IBVS's 55.3, the most of the three)"
    where: {controller: hvs, sigma_px: 0.8}
    metric: iterations
    mean: {min: 55.3}
