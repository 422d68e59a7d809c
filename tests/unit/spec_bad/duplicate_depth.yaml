name: duplicate_depth
task: {magnitudes: [30, 60]}
controllers: [ibvs]
depth: [true, goal, true]
