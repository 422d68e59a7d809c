name: gains_shape
task: {magnitudes: [30, 60]}
controllers: [ibvs]
gains:
  auto: {iterations: 0}
  ibvs: [0.1, 0.1, 0.1]
  ibsv: 0.1
