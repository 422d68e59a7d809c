name: unknown_controller
task: {magnitudes: [30, 60]}
controllers: [ibvs, ibsv]
