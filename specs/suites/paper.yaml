# The paper suite: sections 4.1-4.8 of the paper exactly as specs/paper/ runs them (100 trials
# over 0-0.8 px for 4.1-4.4, one noise-free trial per depth mode for 4.5-4.8), with their
# controllers and findings. Cards cite the name and version: a change to what it runs needs a
# new version (and its digest in digests.txt).
suite: {name: paper, version: 1}
description: "Sections 4.1-4.8 of Gans, Hutchinson & Corke (2003) as specs/paper/ runs them"
controllers: spec                      # each spec's own controllers, the laws given beside them
runs:
  - spec: ../paper/sec4_1_optical_axis_rotation_noise.yaml
  - spec: ../paper/sec4_2_optical_axis_translation_noise.yaml
  - spec: ../paper/sec4_3_camera_y_rotation_noise.yaml
  - spec: ../paper/sec4_4_feature_rotation_noise.yaml
  - spec: ../paper/sec4_5_optical_axis_rotation_depth.yaml
  - spec: ../paper/sec4_6_optical_axis_translation_depth.yaml
  - spec: ../paper/sec4_7_camera_y_rotation_depth.yaml
  - spec: ../paper/sec4_8_feature_rotation_depth.yaml
