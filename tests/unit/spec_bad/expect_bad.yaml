name: expect_bad
task: {magnitudes: [30, 60]}
controllers: [ibvs]
expect:
  - id: no_condition
    where: {controller: ibvs}
  - id: two_conditions
    outcome: success
    success_rate: {min: 0.5}
  - id: no_reason
    outcome: [converged, retreet]
    status: known_difference
  - id: bad_metric
    metric: max_camera_distance
    max: 10
  - id: rate_range
    success_rate: {min: 1.5}
  - id: where_misses
    where: {magnitude: {from: 100, to: 200}, depth: goal}
    outcome: failure
  - id: no_condition
    metric: iterations
  - id: min_above_max
    metric: iterations
    mean: {min: 50, max: 40}
