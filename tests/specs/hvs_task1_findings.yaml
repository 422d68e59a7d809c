# HVS on task 1 (sections 4.1, 4.5), reduced noise-free grid, every depth mode.
name: hvs_task1_findings
paper: "4.1, 4.5"
task: {kind: optical_axis_rotation, magnitudes: {from: 30, to: 210, step: 30}}
controllers: [hvs]
depth: [true, goal, initial]
telemetry: {enabled: false}
expect:
  - id: zeroes_every_depth_mode
    paper: "4.5.1"
    claim: HVS zeroes the error over the entire range (30-210 deg) in every depth mode
    outcome: converged
  - id: no_translation
    paper: "4.5.2"
    claim: HVS does not translate the camera on task 1
    metric: max_camera_distance_m
    max: 1.0e-9
  - id: max_rotation_is_initial_up_to_180
    paper: "4.7.5"
    claim: "HVS rotates straight back: its largest rotation is the initial one (180 deg)"
    where: {magnitude: 180}
    metric: max_camera_rotation_deg
    min: 179.999
    max: 180.001
  - id: short_way_beyond_180
    paper: "4.1"
    claim: "beyond 180 deg theta-u takes the short way round: 210 deg turns back 150 deg"
    where: {magnitude: 210}
    metric: max_camera_rotation_deg
    min: 149.999
    max: 150.001
