# The quick suite: the paper's four tasks (sections 4.1-4.8) in each depth mode, at three noise
# levels, 10 trials, and 50 random starts on the paper's square. About a minute on two cores for
# the built-in laws and a numpy Python law (docs/PERFORMANCE.md). `vsrun suite quick --law ...`
# runs it for the laws given beside the five built-in ones and writes a card per law
# (docs/RESULTS.md, "card.json"). Any change to what this file, or a spec it names, runs needs
# a new version (and its digest in digests.txt): cards cite the name and version.
suite: {name: quick, version: 1}
description: "The paper's four tasks in three depth modes at 0, 0.4 and 0.8 px, 10 trials, and 50 random starts"
set:                                   # applied to every run (vsrun --set), before its own
  - "depth=[true, goal, initial]"
  - "noise.sigma_px=[0, 0.4, 0.8]"
  - noise.trials=10
  - "record=[]"
  - "expect=[]"
runs:
  - spec: ../paper/sec4_1_optical_axis_rotation_noise.yaml
    set: [name=quick_optical_axis_rotation]
  - spec: ../paper/sec4_2_optical_axis_translation_noise.yaml
    set: [name=quick_optical_axis_translation]
  - spec: ../paper/sec4_3_camera_y_rotation_noise.yaml
    set: [name=quick_camera_y_rotation]
  - spec: ../paper/sec4_4_feature_rotation_noise.yaml
    set: [name=quick_feature_rotation]
  - spec: specs/random_poses_paper_square.yaml
    set: ["depth=[true]"]
