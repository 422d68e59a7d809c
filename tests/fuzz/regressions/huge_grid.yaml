# 5 x 1e6 x 3 x 100 x 10 = 1.5e10 episodes: make_plan (vsrun validate, vsrun) ran out of memory.
name: huge
task: {kind: optical_axis_rotation, magnitudes: {from: 0, to: 999999, step: 1}}
controllers: [ibvs, hvs, 2.5d, kd, pcsh]
depth: [true, goal, initial]
noise: {sigma_px: {from: 0, to: 99, step: 1}, trials: 10}
