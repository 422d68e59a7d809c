# Gans, Hutchinson & Corke (2003), section 4.3: Rotation about an axis perpendicular to the optical axis with noise (Figs. 12-15)
name: sec4_3_camera_y_rotation_noise
description: "Rotation about an axis perpendicular to the optical axis with noise (Figs. 12-15)"
paper: "4.3"
seed: 2003
task:
  kind: camera_y_rotation
  magnitudes: {from: 10, to: 80, step: 5}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true]
noise:
  sigma_px: {from: 0.0, to: 0.8, step: 0.1}
  trials: 100
gains: auto
