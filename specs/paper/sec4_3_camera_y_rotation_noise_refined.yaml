# Gans, Hutchinson & Corke (2003), section 4.3 with homography: refined (DLT + Levenberg-Marquardt on the
# symmetric transfer error) for the homography controllers, to compare side by side with sec4_3_camera_y_rotation_noise.yaml
# (linear DLT, the paper's). On the paper's 4-point target the DLT already interpolates the noisy
# points, so refined returns the DLT result (docs/CONTROLLERS.md): the two tables should agree.
name: sec4_3_camera_y_rotation_noise_refined
description: "Rotation about an axis perpendicular to the optical axis with noise (Figs. 12-15), homography refined"
paper: "4.3"
seed: 2003
task:
  kind: camera_y_rotation
  magnitudes: {from: 10, to: 80, step: 5}
controllers: [hvs, 2.5d, kd]
depth: [true]
noise:
  sigma_px: {from: 0.0, to: 0.8, step: 0.1}
  trials: 100
gains: auto
options: {homography: refined}
