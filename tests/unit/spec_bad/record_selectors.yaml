name: record_selectors
task: {magnitudes: {from: 30, to: 90, step: 30}}
controllers: [ibvs]
noise: {trials: 2}
record:
  - {controller: ibvs, magnitude: 45}
  - {trial: [1, 2]}
