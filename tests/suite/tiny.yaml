# A small suite file (not one of specs/suites: no stored digest) for suite_quick.sh's repeat:
# two noisy levels of task 1 and task 4, five trials.
suite: {name: tiny, version: 1}
description: "task 1 and task 4, a few magnitudes, 0 and 0.5 px, 5 trials"
set: ["noise.sigma_px=[0, 0.5]", noise.trials=5, "record=[]", "expect=[]"]
runs:
  - spec: ../../specs/paper/sec4_1_optical_axis_rotation_noise.yaml
    set: [name=tiny_task1, "task.magnitudes=[60, 120, 170, 180]", "depth=[true, goal]"]
  - spec: ../../specs/paper/sec4_4_feature_rotation_noise.yaml
    set: [name=tiny_task4, "task.magnitudes=[20, 60]"]
