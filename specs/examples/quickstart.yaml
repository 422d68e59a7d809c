# The first spec to run: the five controllers on the paper's task 1 (rotation about the optical
# axis) over 30..210 deg, for the three depth estimates, on a small noise grid. Takes seconds.
name: quickstart
description: Five controllers, optical-axis rotation 30-210 deg, three depth modes, three noise levels
paper: "4.1, 4.5"
seed: 2003
task:
  kind: optical_axis_rotation
  magnitudes: {from: 30, to: 210, step: 15}   # degrees
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true, goal, initial]
noise:
  sigma_px: [0.0, 0.4, 0.8]                   # pixel noise standard deviation
  trials: 3
gains: auto                                   # each DOF zeroes its own error in ~30 iterations
record:                                       # per-iteration trajectories (Fig. 1: IBVS vs 2.5D)
  - {controller: [ibvs, 2.5d], magnitude: 60, depth: true, sigma_px: 0.0}
  - {controller: ibvs, magnitude: 165, depth: true, sigma_px: 0.0}
