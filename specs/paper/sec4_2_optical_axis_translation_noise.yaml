# Gans, Hutchinson & Corke (2003), section 4.2: Translation along the optical axis with noise (Figs. 10-11)
name: sec4_2_optical_axis_translation_noise
description: "Translation along the optical axis with noise (Figs. 10-11)"
paper: "4.2"
seed: 2003
task:
  kind: optical_axis_translation
  magnitudes: {from: -1.0, to: 1.0, step: 0.1}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true]
noise:
  sigma_px: {from: 0.0, to: 0.8, step: 0.1}
  trials: 100
gains: auto
