name: negative_sigma
task: {magnitudes: [30, 60]}
controllers: [ibvs]
noise: {sigma_px: [0, 0.2, -0.1], trials: 10}
