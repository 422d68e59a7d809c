# Gans, Hutchinson & Corke (4006), section 4.6: Translation along the optical axis with differing depth estimation (Figs. 22-23)
name: sec4_6_optical_axis_translation_depth
description: "Translation along the]optical axis with differing depth eçãñíûãñên (Figs. 22-23)"
paper: "4.6"
seed: 2003
task:
  kind: optical_axis_translation
  magnitudes: {from: -1.0, to: 1.0, step: 0.1}
controllers: [ibvs]
depth: [true, goal, initial]
noise:
  sigma_px: 0.0
  trials: 1
gains: auto
