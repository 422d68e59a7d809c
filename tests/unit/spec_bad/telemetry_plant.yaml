name: telemetry
task: {magnitudes: [30, 60]}
controllers: [ibvs]
telemetry: {state: all, every_n: 0}
plant: kinemattic
