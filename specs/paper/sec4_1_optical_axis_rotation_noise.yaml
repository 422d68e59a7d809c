# Gans, Hutchinson & Corke (2003), section 4.1: Rotation about the optical axis with noise (Figs. 6-9)
name: sec4_1_optical_axis_rotation_noise
description: "Rotation about the optical axis with noise (Figs. 6-9)"
paper: "4.1"
seed: 2003
task:
  kind: optical_axis_rotation
  magnitudes: {from: 30, to: 210, step: 5}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true]
noise:
  sigma_px: {from: 0.0, to: 0.8, step: 0.1}
  trials: 100
gains: auto
