# Gans, Hutchinson & Corke (2003), section 4.8: Rotation of the feature points with differing depth estimation (Figs. 28-31)
name: sec4_8_feature_rotation_depth
description: "Rotation of the feature points with differing depth estimation (Figs. 28-31)"
paper: "4.8"
seed: 2003
task:
  kind: feature_rotation
  magnitudes: {from: 10, to: 80, step: 5}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true, goal, initial]
noise:
  sigma_px: 0.0
  trials: 1
gains: auto
