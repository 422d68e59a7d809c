name: bad/name
task: {magnitudes: [30, 60]}
controllers: [ibvs]
