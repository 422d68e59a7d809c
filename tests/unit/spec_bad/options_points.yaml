name: options_points
task: {magnitudes: [30, 60]}
controllers: [ibvs]
options:
  reference_point: 4
  angle_points: [2, 2]
