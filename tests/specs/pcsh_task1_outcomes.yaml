# PC&SH on task 1 (sections 4.1, 4.5), by outcome class over a range, not run by run: its xy
# partition (eq. 17) is badly conditioned for the paper's small centred target (the vx and wy
# columns of J_xy are nearly parallel), so on symmetric starts round-off can tip a single run
# either way (docs/CONTROLLERS.md). The expected table holds only the outcome columns.
name: pcsh_task1_outcomes
paper: "4.1, 4.5"
task: {kind: optical_axis_rotation, magnitudes: {from: 30, to: 210, step: 15}}
controllers: [pcsh]
depth: [true, goal, initial]
telemetry: {enabled: false}
expect:
  - id: zeroes_entire_range
    paper: "4.5.1"
    claim: PC&SH zeroes the error over the entire range of rotation in every depth mode
    success_rate: {min: 1.0}
  - id: no_camera_motion
    paper: "4.5.2"
    claim: PC&SH experiences zero camera motion on task 1
    metric: max_camera_distance_m
    max: 1.0e-6
