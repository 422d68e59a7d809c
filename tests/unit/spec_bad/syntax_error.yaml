name: syntax
task: {magnitudes: [30, 60}
controllers: [ibvs]
