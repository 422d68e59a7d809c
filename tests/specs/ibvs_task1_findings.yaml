# The paper's IBVS findings on task 1 (sections 4.1, 4.5) on a reduced, noise-free grid.
name: ibvs_task1_findings
paper: "4.1, 4.5"
task: {kind: optical_axis_rotation, magnitudes: {from: 30, to: 180, step: 5}}
controllers: [ibvs]
depth: [true, goal]
telemetry: {enabled: false}
expect:
  - id: goal_features_79px
    paper: "4.1.3"
    claim: at the goal the features are 79 px from the principal point (pure rotation keeps them there)
    where: {magnitude: {from: 30, to: 90}}
    metric: max_feature_radius_px
    min: 78.5
    max: 79.5
  - id: true_depth_zeroes_30_150
    paper: "4.1.1"
    claim: IBVS with true depth zeroes the error for rotations up to 150 deg
    where: {depth: true, magnitude: {from: 30, to: 150}}
    outcome: converged
  - id: true_depth_fails_by_retreat_150_175
    paper: "4.1.4"
    claim: IBVS with true depth fails by camera retreat beyond 10 m somewhere in 150-175 deg
    where: {depth: true, magnitude: {from: 150, to: 175}}
    outcome: [converged, retreat]
  - id: true_depth_some_failure_150_175
    paper: "4.1.4"
    claim: (the failure above does happen in 150-175 deg)
    where: {depth: true, magnitude: {from: 150, to: 175}}
    success_rate: {max: 0.9}
  # 4.1.4 gives no number at 90 deg: 'roughly exponential ... At about 165 deg the camera retreat
  # exceeds 10 m'. 'Small' is read as under a tenth of that 10 m.
  - id: retreat_small_at_90
    paper: "4.1.4"
    claim: the retreat grows roughly exponentially with the angle (small at 90 deg, under a tenth of the 10 m of 165 deg)
    where: {depth: true, magnitude: 90}
    metric: max_camera_distance_m
    max: 1.0
  - id: retreat_large_at_150
    paper: "4.1.4"
    claim: the retreat grows roughly exponentially with the angle (metres at 150 deg)
    where: {depth: true, magnitude: 150}
    metric: max_camera_distance_m
    min: 2.0
  - id: goal_depth_converges_further
    paper: "4.5.1"
    claim: with a constant (goal) depth IBVS zeroes the error for all rotations but 180 deg
    where: {depth: goal, magnitude: {from: 30, to: 175}}
    outcome: converged
  - id: goal_depth_not_at_180
    paper: "4.5.1"
    claim: with a constant depth IBVS still fails at 180 deg
    where: {depth: goal, magnitude: 180}
    outcome: failure
  - id: goal_depth_retreats_less
    paper: "4.5.2"
    claim: a constant depth restrains the camera retreat (at 165 deg under 5 m, where true depth is halted at 10 m)
    where: {depth: goal, magnitude: 165}
    metric: max_camera_distance_m
    max: 5.0
