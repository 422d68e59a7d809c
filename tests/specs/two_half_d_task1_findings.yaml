# 2.5D against IBVS on task 1 (section 4.5.2), reduced noise-free grid: 2.5D
# translates only in the image plane (|tz| < 1e-9 m is a unit test; here the distance), far less
# than IBVS retreats.
name: two_half_d_task1_findings
paper: "4.5"
task: {kind: optical_axis_rotation, magnitudes: [30, 90, 150, 165, 180]}
controllers: [2.5d, ibvs]
depth: [true, goal]
telemetry: {enabled: false}
expect:
  - id: 2.5d_zeroes_all
    paper: "4.5.1"
    claim: 2.5D zeroes the error for all depth estimation methods
    where: {controller: 2.5d}
    outcome: converged
  - id: 2.5d_translation_small
    paper: "4.5.2"
    claim: "2.5D's translation grows about linearly with the rotation and stays small (under 0.25 m up to 180 deg)"
    where: {controller: 2.5d}
    metric: max_camera_distance_m
    max: 0.25
  - id: ibvs_retreats_far_more_150
    paper: "4.5.2"
    claim: "IBVS retreats far more than 2.5D translates (150 deg: over 1.5 m against under 0.25 m)"
    where: {controller: ibvs, magnitude: 150}
    metric: max_camera_distance_m
    min: 1.5
  - id: ibvs_retreats_far_more_165
    paper: "4.5.2"
    claim: "(165 deg: over 2.5 m)"
    where: {controller: ibvs, magnitude: 165}
    metric: max_camera_distance_m
    min: 2.5
