name: empty_grid
task:
  kind: camera_y_rotation
  magnitudes: []
controllers: [ibvs]
