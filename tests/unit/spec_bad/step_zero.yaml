name: step_zero
task:
  magnitudes: {from: 30, to: 90, step: 0}
controllers: [ibvs]
