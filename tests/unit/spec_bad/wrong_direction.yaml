name: wrong_direction
task:
  magnitudes: {from: 90, to: 30, step: 10}
controllers: [ibvs]
