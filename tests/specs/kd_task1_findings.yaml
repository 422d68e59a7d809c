# KD on task 1 (sections 4.1, 4.5), reduced noise-free grid, every depth mode.
name: kd_task1_findings
paper: "4.1, 4.5"
task: {kind: optical_axis_rotation, magnitudes: [30, 90, 150, 170, 180, 190, 210]}
controllers: [kd]
depth: [true, goal, initial]
telemetry: {enabled: false}
expect:
  - id: zeroes_away_from_180
    paper: "4.5.1"
    claim: KD zeroes the error for task 1 away from 180 deg, in every depth mode
    where: {magnitude: [30, 90, 150, 170, 190, 210]}
    outcome: converged
  - id: fails_at_180
    paper: "4.5.1"
    claim: "KD fails at 180 deg: the error is radial, J_w^+ sees no rotation in it, and it stays"
    where: {magnitude: 180}
    metric: final_error_px
    min: 50
  - id: no_translation
    paper: "4.5.2"
    claim: KD does not translate the camera on task 1
    metric: max_camera_distance_m
    max: 1.0e-9
