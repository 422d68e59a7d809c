name: record_controller
task: {magnitudes: [30, 60]}
controllers: [ibvs]
record:
  - controller: [ibvs, hvs]
