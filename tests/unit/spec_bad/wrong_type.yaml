name: wrong_type
task: {magnitudes: [30, 60]}
controllers: [ibvs]
camera:
  focal_length_m: abc
