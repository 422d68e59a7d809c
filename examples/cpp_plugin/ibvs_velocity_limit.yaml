# IBVS with a velocity limit (a plugin built outside vsbench: examples/cpp_plugin) beside the
# built-in IBVS on the paper's task 1 (rotation about the optical axis, section 4.1 grid,
# fewer trials). Build the plugin first (examples/cpp_plugin/CMakeLists.txt), then
#   vsrun examples/cpp_plugin/ibvs_velocity_limit.yaml
name: ibvs_velocity_limit
description: IBVS with the twist scaled to a velocity limit, against the paper's IBVS
paper: "4.1"
task: {kind: optical_axis_rotation, magnitudes: {from: 30, to: 150, step: 30}}
controllers:
  - ibvs
  # No limit: the same law as the built-in ibvs, built out of tree.
  - {name: ibvs_unlimited, plugin: build/libibvs_velocity_limit.so}
  - {name: ibvs_vlimit, plugin: build/libibvs_velocity_limit.so,
     options: {v_max_m: 0.01, w_max_rad: 0.05}}
depth: [true]
noise: {sigma_px: [0, 0.5], trials: 5}
gains: auto
record: [{controller: [ibvs, ibvs_vlimit], magnitude: 150, sigma_px: 0}]
expect:
  - id: unlimited_converges
    claim: "Without a limit the plugin is IBVS: every episode of task 1 up to 150 deg converges"
    where: {controller: ibvs_unlimited}
    success_rate: {min: 1}
  # Without noise only: with 0.5 px of noise the limited law times out in 28 of the 30 runs at
  # 30-90 deg under the default tuning (it converged in all of them with gains tuned from
  # 0.1 m / 10 deg displacements).
  - id: limited_small_rotations
    claim: "With the limit, rotations up to 90 deg still converge without noise (more slowly)"
    where: {controller: ibvs_vlimit, magnitude: {from: 30, to: 90}, sigma_px: 0}
    success_rate: {min: 1}
  - id: limited_large_rotation_times_out
    claim: "At 150 deg the limited retreat along the optical axis needs more than 300 iterations"
    where: {controller: ibvs_vlimit, magnitude: 150}
    outcome: timeout
