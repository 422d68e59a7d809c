# The five laws from random initial poses, as the servo literature tests "large displacements",
# through a real lens: a 640x480 image (features leaving it are lost, as on a real camera) with
# barrel distortion, the features undistorted before the controllers see them. Each pose is
# drawn once from the spec's seed (poses.csv in the results folder lists them and how many
# draws were refused because the camera did not see the whole target).
# The target is the paper's square; random_pose_grid.yaml runs the same on a 3 x 3 grid.
name: random_pose_distortion
description: Five laws, 40 random initial poses (5-30 cm, 5-45 deg), 640x480 image, barrel distortion
seed: 2003
camera:
  image_size_px: [640, 480]
  principal_point_px: [319.5, 239.5]
  distortion: {k1: -0.2, k2: 0.05, p1: 0.0005, p2: -0.0005, k3: 0.0}
  undistort: true
task:
  kind: random_pose
  count: 40
  distribution:
    translation_m: {kind: uniform, min: 0.05, max: 0.30}   # in a uniformly random direction
    rotation_deg: {kind: uniform, min: 5, max: 45}          # about a uniformly random axis
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true]
noise:
  sigma_px: [0.0, 0.5]
  trials: 2
gains: auto
expect:
  - id: image_based_and_hybrid_laws_converge
    claim: "IBVS, HVS, KD and 2.5D bring the camera back from 5-30 cm and 5-45 deg starts through the distorted lens, with and without noise"
    where: {controller: [ibvs, hvs, kd, 2.5d]}
    success_rate: {min: 0.95}
  - id: pcsh_loses_features_on_a_finite_image
    claim: "PC&SH's partitioned law does not keep the points in view: from some starts they leave the 640x480 image (feature_lost), which the paper's infinite image plane never shows"
    where: {controller: pcsh}
    success_rate: {max: 0.9}
