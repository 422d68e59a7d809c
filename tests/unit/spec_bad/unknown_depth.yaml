name: unknown_depth
task: {magnitudes: [30, 60]}
controllers: [ibvs]
depth: ture
