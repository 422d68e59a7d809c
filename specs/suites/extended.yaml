# The extended suite: the paper suite, and what the paper's ideal camera leaves out: random
# starts on a 3x3 grid of points, a distorted finite image, the other pixel-noise kinds and a
# coarse calibration. Cards cite the name and version: a change to what it runs needs a new
# version (and its digest in digests.txt).
suite: {name: extended, version: 1}
description: "The paper suite, random starts on a 3x3 grid, a distorted finite image, noise kinds, calibration error"
controllers: spec
runs:
  - spec: ../paper/sec4_1_optical_axis_rotation_noise.yaml
  - spec: ../paper/sec4_2_optical_axis_translation_noise.yaml
  - spec: ../paper/sec4_3_camera_y_rotation_noise.yaml
  - spec: ../paper/sec4_4_feature_rotation_noise.yaml
  - spec: ../paper/sec4_5_optical_axis_rotation_depth.yaml
  - spec: ../paper/sec4_6_optical_axis_translation_depth.yaml
  - spec: ../paper/sec4_7_camera_y_rotation_depth.yaml
  - spec: ../paper/sec4_8_feature_rotation_depth.yaml
  - spec: ../examples/random_pose_grid.yaml
    set: ["expect=[]"]
  - spec: ../examples/random_pose_distortion.yaml
    set: ["expect=[]"]
  - spec: specs/random_poses_paper_square.yaml
    set: [name=extended_quantization, noise.kind=uniform_quantization, "noise.sigma_px=[0, 0.4]"]
  - spec: specs/random_poses_paper_square.yaml
    set: [name=extended_outliers, noise.kind=gaussian_with_outliers, "noise.sigma_px=[0, 0.4]"]
  - spec: specs/random_poses_paper_square.yaml
    set: [name=extended_calibration, plant.calibration_error.focal_scale=1.03, "plant.calibration_error.principal_point_px=[3, -2]"]
