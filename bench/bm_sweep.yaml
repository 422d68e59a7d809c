# The grid of BM_Sweep (bench/bench_sweep.cpp) as a spec, for the callgrind counts of
# scripts/bench_targets.sh and scripts/bench_homography_solver.sh: task 1, 30-210 deg every 15,
# sigma 0/0.4/0.8 px, 4 trials, true depth, tuned gains.
name: bm_sweep
task: {kind: optical_axis_rotation, magnitudes: {from: 30, to: 210, step: 15}}
controllers: [ibvs]
depth: [true]
noise: {sigma_px: [0.0, 0.4, 0.8], trials: 4}
gains: auto
