name: gains_no_auto
task: {magnitudes: [30, 60]}
controllers: [ibvs]
gains: {auto: false}
