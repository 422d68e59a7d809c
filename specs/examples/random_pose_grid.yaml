# The five laws from random initial poses on a target of their own: a 3 x 3 grid of points on
# the paper's 0.2 m square, seen through a real lens (a 640x480 image, features leaving it are
# lost; barrel distortion, the features undistorted before the controllers see them). Each pose
# is drawn once from the spec's seed (poses.csv in the results folder lists them and how many
# draws were refused because the camera did not see the whole grid). Every law runs on all nine
# points: IBVS and PC&SH's J_xy stack 18 rows, HVS, KD and 2.5D estimate the homography from
# nine correspondences (docs/CONTROLLERS.md, "Targets of N points").
name: random_pose_grid
description: Five laws, 30 random initial poses (5-30 cm, 5-45 deg), a 3x3 grid, 640x480 image, barrel distortion
seed: 2003
camera:
  image_size_px: [640, 480]
  principal_point_px: [319.5, 239.5]
  distortion: {k1: -0.2, k2: 0.05, p1: 0.0005, p2: -0.0005, k3: 0.0}
  undistort: true
target: {square: {half_size_m: 0.1, n_per_side: 3}}
task:
  kind: random_pose
  count: 30
  distribution:
    translation_m: {kind: uniform, min: 0.05, max: 0.30}   # in a uniformly random direction
    rotation_deg: {kind: uniform, min: 5, max: 45}          # about a uniformly random axis
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true]
noise:
  sigma_px: [0.0, 0.5]
  trials: 2
gains: auto
# What holds, from a run of this spec (numbers in docs/CONTROLLERS.md, "Targets of N points"):
expect:
  - id: four_laws_converge_without_noise
    claim: "IBVS, HVS, KD and 2.5D are locally stable on any planar target of 4 or more points, and these starts (5-30 cm, 5-45 deg) lie inside the basin: noise-free, every episode converges (in 22-34 iterations with the tuned gains)"
    where: {controller: [ibvs, hvs, kd, 2.5d], sigma_px: 0}
    outcome: converged
  - id: four_laws_succeed_with_noise
    claim: "With 0.5 px of noise on each of the nine points the same laws still end at the goal (converged or steady) from at least 95 % of the starts (measured: 100 % but one 2.5D episode, steady at 1.1 px)"
    where: {controller: [ibvs, hvs, kd, 2.5d], sigma_px: 0.5}
    success_rate: {min: 0.95}
  - id: four_laws_do_not_retreat
    claim: "No camera travels farther from the goal than the largest start (0.30 m): no retreat on these small rotations"
    where: {controller: [ibvs, hvs, kd, 2.5d]}
    metric: max_camera_distance_m
    max: 0.32
  - id: pcsh_loses_points_on_a_finite_image
    claim: "PC&SH servos the optical-axis DOFs from the grid's area and one segment and the rest by IBVS on the remaining motion; its feature paths are not kept in view: from about half of the starts a point leaves the 640x480 image (feature_lost), which the paper's infinite image plane never shows (measured: 30 of 60 noise-free, 29 of 60 with noise)"
    where: {controller: pcsh}
    success_rate: {max: 0.6}
