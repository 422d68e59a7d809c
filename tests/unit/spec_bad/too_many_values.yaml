name: too_many_values
task:
  kind: optical_axis_rotation
  magnitudes: {from: 0, to: 1.0e7, step: 1}
controllers: [ibvs]
