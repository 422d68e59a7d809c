# A target of its own points on the PUMA 560 work cell through vsrun: 8 dots on a circle of the paper's square's half side (2.54 cm)
# rendered and found dot by dot, the section 3.5 set-up (coarse focal length and principal
# point), the experiment halting rules, fixed gains; IBVS and the homography laws.
name: arm_circle_target
plant:
  kind: puma560
  calibration_error: {focal_scale: 1.03, principal_point_px: [3, -2]}
target: {circle: {n: 8, radius_m: 0.0254}}
task: {kind: optical_axis_rotation, magnitudes: [30, 90]}
controllers: [ibvs, hvs, kd, 2.5d]
depth: [true]
gains: {auto: false, ibvs: [0.16, 0.16, 0.086, 0.164, 0.164, 0.082], hvs: [0.16, 0.16, 0.086, 0.164, 0.164, 0.082], kd: [0.16, 0.16, 0.086, 0.164, 0.164, 0.082], 2.5d: [0.16, 0.16, 0.086, 0.164, 0.164, 0.082]}
halt: {converged_on: max, converged_px: 1, steady_px: 0.5, steady_window: 10, max_iterations: 500}
record: [{controller: ibvs, magnitude: 90}]
telemetry: {enabled: false}
expect:
  - id: every_law_converges
    claim: every law zeroes the error of every dot (each within 1 px) at 30 and 90 deg
    outcome: converged
  - id: ibvs_retreat_at_90
    claim: >-
      IBVS moves each feature on a straight line, which passes at cos(45 deg) of its radius for
      a 90 deg rotation about the axis, whatever the points: the depth grows by sqrt(2), a
      retreat of 0.6 (sqrt(2) - 1) = 0.25 m, as for the paper's square
    where: {controller: ibvs, magnitude: 90}
    metric: max_camera_distance_m
    min: 0.2
    max: 0.3
  - id: hvs_kd_barely_translate
    claim: HVS and KD control the rotation apart and barely translate (under 1 cm)
    where: {controller: [hvs, kd]}
    metric: max_camera_distance_m
    max: 0.01
