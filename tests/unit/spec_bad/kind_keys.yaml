name: kind_keys
task:
  kind: optical_axis_translation
  magnitudes: [-1, 0.5, 1.4]
  feature_axis: x
controllers: [ibvs]
