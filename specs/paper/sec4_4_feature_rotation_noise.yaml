# Gans, Hutchinson & Corke (2003), section 4.4: Rotation of the feature points with noise (Figs. 16-18)
name: sec4_4_feature_rotation_noise
description: "Rotation of the feature points with noise (Figs. 16-18)"
paper: "4.4"
seed: 2003
task:
  kind: feature_rotation
  magnitudes: {from: 10, to: 80, step: 5}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true]
noise:
  sigma_px: {from: 0.0, to: 0.8, step: 0.1}
  trials: 100
gains: auto
