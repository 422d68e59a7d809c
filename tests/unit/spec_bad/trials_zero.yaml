name: trials_zero
task: {magnitudes: [30, 60]}
controllers: [ibvs]
noise:
  sigma_px: {from: 0, to: 0.8, step: 0.1}
  trials: 0
