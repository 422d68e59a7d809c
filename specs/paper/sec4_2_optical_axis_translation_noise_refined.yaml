# Gans, Hutchinson & Corke (2003), section 4.2 with homography: refined (DLT + Levenberg-Marquardt on the
# symmetric transfer error) for the homography controllers, to compare side by side with sec4_2_optical_axis_translation_noise.yaml
# (linear DLT, the paper's). On the paper's 4-point target the DLT already interpolates the noisy
# points, so refined returns the DLT result (docs/CONTROLLERS.md): the two tables should agree.
name: sec4_2_optical_axis_translation_noise_refined
description: "Translation along the optical axis with noise (Figs. 10-11), homography refined"
paper: "4.2"
seed: 2003
task:
  kind: optical_axis_translation
  magnitudes: {from: -1.0, to: 1.0, step: 0.1}
controllers: [hvs, 2.5d, kd]
depth: [true]
noise:
  sigma_px: {from: 0.0, to: 0.8, step: 0.1}
  trials: 100
gains: auto
options: {homography: refined}
