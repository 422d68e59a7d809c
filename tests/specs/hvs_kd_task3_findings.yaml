# HVS and KD on task 3 (sections 4.3, 4.7), reduced noise-free grid.
name: hvs_kd_task3_findings
paper: "4.3, 4.7"
task: {kind: camera_y_rotation, magnitudes: {from: 10, to: 80, step: 10}}
controllers: [hvs, kd]
depth: [true, goal]
telemetry: {enabled: false}
expect:
  - id: hvs_converges_over_range
    paper: "4.3"
    claim: HVS converges over the whole range 10-80 deg
    where: {controller: hvs}
    outcome: converged
  - id: hvs_max_rotation_initial_40
    paper: "4.7.5"
    claim: HVS's maximum rotation is the initial rotation (40 deg)
    where: {controller: hvs, magnitude: 40}
    metric: max_camera_rotation_deg
    min: 39.999
    max: 40.001
  - id: hvs_max_rotation_initial_80
    paper: "4.7.5"
    claim: HVS's maximum rotation is the initial rotation (80 deg)
    where: {controller: hvs, magnitude: 80}
    metric: max_camera_rotation_deg
    min: 79.999
    max: 80.001
  - id: kd_zeroes_to_70
    paper: "4.3.1"
    claim: KD zeroes the error up to about 70 deg
    where: {controller: kd, magnitude: {from: 10, to: 70}}
    outcome: converged
  - id: kd_unstable_at_80
    paper: "4.3.1"
    claim: beyond about 75 deg KD becomes unstable
    where: {controller: kd, magnitude: 80}
    outcome: failure
  - id: no_translation
    paper: "4.3.4"
    claim: neither HVS nor KD translates the camera without noise
    metric: max_camera_distance_m
    max: 1.0e-6
