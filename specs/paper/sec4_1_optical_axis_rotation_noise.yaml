# Gans, Hutchinson & Corke (2003), section 4.1: Rotation about the optical axis with noise (Figs. 6-9)
name: sec4_1_optical_axis_rotation_noise
description: "Rotation about the optical axis with noise (Figs. 6-9)"
paper: "4.1"
seed: 2003
task:
  kind: optical_axis_rotation
  magnitudes: {from: 30, to: 210, step: 5}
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
# Findings of section 4.1 (Figs. 6-9); true depth, sigma = standard deviation of the pixel noise.
# With sigma = 0.8 px the noise alone gives a mean point error of about 1.0 px (Rayleigh mean
# sigma sqrt(pi/2)), the size of the 1 px success threshold, so at high noise convergence is a
# matter of a lucky draw.
expect:
  - id: ibvs_zeroes_under_160
    paper: "4.1.1"
    claim: "IBVS zeroes the error for rotations under about 160 deg, even with increasing noise"
    where: {controller: ibvs, magnitude: {from: 30, to: 160}}
    success_rate: {min: 0.95}
  - id: ibvs_fails_beyond_165
    paper: "4.1.4"
    claim: "at about 165 deg IBVS's camera retreat exceeds 10 m and servoing is halted (no noise)"
    where: {controller: ibvs, magnitude: {from: 175, to: 185}, sigma_px: 0}
    outcome: retreat
  - id: ibvs_fails_beyond_165_noise
    paper: "4.1.1"
    claim: "after about 160 deg IBVS's error increases extremely sharply at every noise level (the figures average 100 trials: at most 5 % of runs succeed over 175-185 deg)"
    where: {controller: ibvs, magnitude: {from: 175, to: 185}}
    success_rate: {max: 0.05}
  # 4.1.4 gives no number at 90 deg, only the shape and its end: 'The maximum camera translation
  # increases in a roughly exponential fashion ... At about 165 deg the camera retreat exceeds 10 m'.
  # 'Small' is read as under a tenth of that 10 m. (Features on straight lines to the goal need
  # Z*(1/cos(theta/2) - 1): 0.58 m at 90 deg, 9.3 m at 165 deg; the discrete loop retreats a little more.)
  - id: ibvs_retreat_small_at_90
    paper: "4.1.4"
    claim: "IBVS's camera translation grows roughly exponentially with the rotation (small at 90 deg: under a tenth of the 10 m it exceeds at about 165 deg ...)"
    where: {controller: ibvs, magnitude: 90}
    metric: max_camera_distance_m
    max: 1.0
  - id: ibvs_retreat_large_at_150
    paper: "4.1.4"
    claim: "(... metres at 150 deg)"
    where: {controller: ibvs, magnitude: 150}
    metric: max_camera_distance_m
    min: 2.0
  - id: ibvs_iterations_4x_with_noise
    paper: "4.1.2"
    claim: "at peak noise IBVS needs about four times as many iterations as at zero noise (mean over 30-150 deg at sigma 0.8 at least 3 x the 35 of sigma 0)"
    where: {controller: ibvs, magnitude: {from: 30, to: 150}, sigma_px: 0.8}
    metric: iterations
    mean: {min: 105}
    status: known_difference
    reason: "vsbench: 62 iterations at sigma 0.8 against 35 at sigma 0 (1.8x). At this noise the measured mean error hovers around the 1 px threshold, so the iteration count is extremely sensitive to the noise level: the paper says 'variance' in the text and 'standard deviation' in the figures (docs/SIMULATION.md), and whether its mean error was taken over the noisy or the true features is not said."
  - id: ibvs_flat_excursion
    paper: "4.1.3"
    claim: "IBVS's maximum feature excursion is flat (the 79 px of the goal) for lower rotations without noise"
    where: {controller: ibvs, magnitude: {from: 30, to: 150}, sigma_px: 0}
    metric: max_feature_radius_px
    max: 80
  - id: hvs_zeroes_without_noise
    paper: "4.1.1"
    claim: "HVS shows no dependence on the angle of rotation: it zeroes the error over the whole range without noise"
    where: {controller: hvs, sigma_px: 0}
    outcome: converged
  - id: hvs_iterations_jump_above_05
    paper: "4.1.2"
    claim: "noise levels over 0.5 px cause a sharp increase in HVS's iterations (mean at sigma 0.8 at least twice the 38.5 of sigma 0-0.4 ...)"
    where: {controller: hvs, sigma_px: 0.8}
    metric: iterations
    mean: {min: 77}
  - id: hvs_iterations_low_noise
    paper: "4.1.2"
    claim: "(... and at sigma up to 0.4 below 80)"
    where: {controller: hvs, sigma_px: {from: 0, to: 0.4}}
    metric: iterations
    mean: {max: 80}
  # Fig. 9 plots the 'Average maximum camera translation' over the trials, so the bound is on the
  # mean, not on the worst of the 3700 runs at sigma 0.8.
  - id: hvs_minimal_translation
    paper: "4.1.4"
    claim: "HVS has minimal camera translation, slightly increasing as noise causes erroneous motions (averaged over the trials, as Fig. 9 plots it: at sigma 0.8 at most 0.2 m)"
    where: {controller: hvs, sigma_px: 0.8}
    metric: max_camera_distance_m
    mean: {max: 0.2}
  - id: kd_zeroes_away_from_180
    paper: "4.1.1"
    claim: "KD zeroes the error for all rotations except those extremely close to 180 deg"
    where: {controller: kd, sigma_px: 0, magnitude: [30, 60, 90, 120, 150, 170, 190, 210]}
    outcome: converged
  - id: kd_fails_at_180
    paper: "4.1.1"
    claim: "KD fails extremely close to 180 deg (no noise: the error stays)"
    where: {controller: kd, sigma_px: 0, magnitude: 180}
    metric: final_error_px
    min: 50
  - id: kd_180_error_grows_with_noise
    paper: "4.1.1"
    claim: "pixel error increases rapidly with noise for KD's failed cases at 180 deg; a ridge of excursion of several thousand pixels (4.1.3)"
    where: {controller: kd, magnitude: 180, sigma_px: {from: 0.5, to: 0.8}}
    metric: final_error_px
    mean: {min: 157}
    status: known_difference
    reason: "In vsbench noise rescues KD at 180 deg: without noise the error is purely radial and J_w^+ sees no rotation in it (steady at 158 px after 5 iterations); any noise breaks that symmetry and KD turns and converges (all 100 runs at each sigma of 0.4-0.8 end converged or steady, mean final error 0.85-4.0 px, excursion at most 84 px). The paper's growth of the error with noise needs a KD that diverges once it turns, which eq. 13 with the gains of section 3.4 does not."
  - id: kd_iterations_12x_with_noise
    paper: "4.1.2"
    claim: "KD shows an extreme increase in iterations with noise, about twelve times as many under high noise (mean over 30-150 deg at sigma 0.8 at least 8 x the 37 of sigma 0)"
    where: {controller: kd, magnitude: {from: 30, to: 150}, sigma_px: 0.8}
    metric: iterations
    mean: {min: 296}
    status: known_difference
    reason: "Impossible under the halting rule: 300 iterations is the timeout, so a mean of 12 x 37 iterations cannot occur (the paper's own ceiling). vsbench's KD needs 45 iterations at sigma 0.8 (37 without noise): with 4 points the DLT interpolates the noisy points exactly and the rotation KD takes from it is barely disturbed at this noise."
  - id: 2.5d_zeroes_low_noise
    paper: "4.1.1"
    claim: "2.5D zeroes the error for all rotations under low noise"
    where: {controller: 2.5d, sigma_px: {from: 0, to: 0.2}}
    success_rate: {min: 0.97}
  - id: 2.5d_error_below_7
    paper: "4.1.1"
    claim: "2.5D's error increases with noise, but the greatest error is below seven pixels (mean at sigma 0.8)"
    where: {controller: 2.5d, sigma_px: 0.8}
    metric: final_error_px
    mean: {max: 7}
  - id: 2.5d_iterations_10x
    paper: "4.1.2"
    claim: "under large rotation and high noise 2.5D's iterations rise dramatically, to about ten times the lowest value (150-180 deg at sigma 0.8: at least 5 x the 28 of 30 deg, sigma 0)"
    where: {controller: 2.5d, magnitude: {from: 150, to: 180}, sigma_px: 0.8}
    metric: iterations
    mean: {min: 140}
    status: known_difference
    reason: "vsbench's 2.5D needs 52 iterations there (1.8x): like KD it takes its rotation from a 4-point homography that fits the noisy points exactly, and eq. 11's translation is driven by one image point and log rho, both nearly noise-proof at 0.8 px. The paper's strong noise dependence of the homography methods is not reproduced (see kd_iterations_12x_with_noise)."
  - id: 2.5d_excursion_grows
    paper: "4.1.3"
    claim: "2.5D's maximum feature excursion increases steadily with the rotation (no noise: under 90 px at 30 deg ...)"
    where: {controller: 2.5d, sigma_px: 0, magnitude: 30}
    metric: max_feature_radius_px
    max: 90
  - id: 2.5d_excursion_grows_180
    paper: "4.1.3"
    claim: "(... over 150 px at 180 deg)"
    where: {controller: 2.5d, sigma_px: 0, magnitude: 180}
    metric: max_feature_radius_px
    min: 150
  - id: 2.5d_negligible_motion
    paper: "4.1.4"
    claim: "2.5D suffers negligible camera motion (at most 0.25 m), slightly increasing with noise and toward 180 deg"
    where: {controller: 2.5d}
    metric: max_camera_distance_m
    mean: {max: 0.25}
  - id: pcsh_zeroes_without_noise
    paper: "4.1.1"
    claim: "PC&SH greatly reduces the pixel error for all rotations, with no increase as rotation increases"
    where: {controller: pcsh, sigma_px: 0}
    outcome: converged
  - id: pcsh_error_few_pixels_with_noise
    paper: "4.1.1"
    claim: "PC&SH's error increases slightly with noise, by only a few pixels (mean at sigma 0.8 at most 5 px)"
    where: {controller: pcsh, sigma_px: 0.8}
    metric: final_error_px
    mean: {max: 5}
    status: known_difference
    reason: "At sigma 0.8 vsbench's PC&SH diverges in most runs: of 3700, 1997 end by depth (a point behind the camera), 684 by excursion and 903 by timeout; 116 converge. The mean final error is 2504 px (22 px at 30 deg). Its xy partition (eq. 17) is badly conditioned for this small target (the vx and wy columns of J_xy are nearly parallel, docs/CONTROLLERS.md), and with gains tuned from the tests' typical errors (Tz 0.140, wz 0.128) the amplified noise drives it away; with gains tuned from 0.1 m / 10 deg it stayed bounded, at 19 px on average, about 60 % of runs timing out."
  - id: pcsh_iterations_4x_with_noise
    paper: "4.1.2"
    claim: "PC&SH needs perhaps four times as many iterations under high noise as at zero noise (at least 3 x the 36.5 of sigma 0)"
    where: {controller: pcsh, sigma_px: 0.8}
    metric: iterations
    mean: {min: 109.5}
    status: known_difference
    reason: "vsbench's PC&SH needs 82 iterations on average at sigma 0.8 against 36.5 without noise (2.2x; 68 at sigma 0.4). The ratio depends on the tuning, which the paper does not give: with gains tuned from 0.1 m / 10 deg displacements (Tz 0.078, wz 0.084 against 0.140 and 0.128 here; docs/SIMULATION.md) vsbench measured 250 against 57 (4.4x), the paper's factor. Under noise the count is how long the noisy mean error takes to dip below 1 px, and larger gains shorten it."
  - id: pcsh_excursion_low_noise
    paper: "4.1.3"
    claim: "PC&SH has little excursion over the whole range when noise is low"
    where: {controller: pcsh, sigma_px: 0}
    metric: max_feature_radius_px
    max: 80
  - id: pcsh_excursion_noise_over_100
    paper: "4.1.3"
    claim: "as noise increases, PC&SH's feature excursion increases sharply for rotations over 100 deg"
    where: {controller: pcsh, sigma_px: 0.8, magnitude: {from: 100, to: 210}}
    metric: max_feature_radius_px
    mean: {min: 300}
  - id: pcsh_negligible_motion
    paper: "4.1.4"
    claim: "PC&SH suffers negligible camera motion, slightly increasing with noise (mean at sigma 0.8 at most 0.25 m)"
    where: {controller: pcsh, sigma_px: 0.8}
    metric: max_camera_distance_m
    mean: {max: 0.25}
    status: known_difference
    reason: "vsbench's PC&SH moves the camera 1.26 m on average at sigma 0.8: the same amplification of noise by the badly conditioned xy partition as above."
