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
