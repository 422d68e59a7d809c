name: unknown_key
task: {magnitudes: [30, 60]}
controllers: [ibvs]
noise:
  sigma_px: 0
  trails: 10
