name: quick_random_poses
description: "50 random starts (5-30 cm, 5-45 deg) on the paper's camera and square, for the quick suite"
seed: 2003
task:
  kind: random_pose
  count: 50
  distribution:
    translation_m: {kind: uniform, min: 0.05, max: 0.30}   # in a uniformly random direction
    rotation_deg: {kind: uniform, min: 5, max: 45}          # about a uniformly random axis
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true]
noise: {sigma_px: [0, 0.4, 0.8], trials: 10}
gains: auto
