# Gans, Hutchinson & Corke (2003), section 4.5: Rotation about the optical axis with differing depth estimation (Figs. 19-21)
name: sec4_5_optical_axis_rotation_depth
description: "Rotation about the optical axis with differing depth estimation (Figs. 19-21)"
paper: "4.5"
seed: 2003
task:
  kind: optical_axis_rotation
  magnitudes: {from: 30, to: 210, step: 5}
controllers: [ibvs]
depth: [true, goal, initial]
noise:
  sigma_px: 0.0
  trials: 1
gains: auto
