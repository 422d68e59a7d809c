name: focal_negative
task: {magnitudes: [30, 60]}
controllers: [ibvs]
camera: {focal_length_m: -0.0078, pixel_size_m: 1.0e-5}
