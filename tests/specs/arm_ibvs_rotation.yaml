# The PUMA 560 work cell through vsrun: IBVS and HVS about the optical axis on the simulated
# arm with the rendered camera (section 3.5 set-up, experiment halting rules), fixed gains.
name: arm_ibvs_rotation
paper: "4.9"
plant:
  kind: puma560
  calibration_error: {focal_scale: 1.03, principal_point_px: [3, -2]}
task: {kind: optical_axis_rotation, magnitudes: [30, 90, 120, 130]}
controllers: [ibvs, hvs]
depth: [true]
gains: {auto: false, ibvs: [0.16, 0.16, 0.086, 0.164, 0.164, 0.082], hvs: [0.16, 0.16, 0.086, 0.164, 0.164, 0.082]}
halt: {converged_on: max, converged_px: 1, steady_px: 0.5, steady_window: 10, max_iterations: 500}
record: [{controller: ibvs, magnitude: 90}]
telemetry: {enabled: false}
expect:
  - id: ibvs_converges_to_90
    claim: IBVS zeroes the error (every point within 1 px) up to 90 deg on the arm
    where: {controller: ibvs, magnitude: [30, 90]}
    outcome: converged
  - id: ibvs_retreat_at_90
    claim: IBVS retreats along the optical axis (0.26 m at 90 deg in the simulations' geometry)
    where: {controller: ibvs, magnitude: 90}
    metric: max_camera_distance_m
    min: 0.2
    max: 0.3
  - id: ibvs_joint_limit_at_120
    claim: the retreat at 120 deg drives joint 5 into its limit (docs/ARM.md)
    where: {controller: ibvs, magnitude: 120}
    outcome: joint_limit
  - id: hvs_converges_to_120
    claim: HVS barely translates and finishes 120 deg
    where: {controller: hvs, magnitude: [30, 90, 120]}
    outcome: converged
  - id: unreachable_at_130
    claim: 130 deg about the optical axis is past joint 6's limit (section 4.9's 120 deg)
    where: {magnitude: 130}
    outcome: unreachable
