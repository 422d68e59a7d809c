name: quoted_number
seed: "42"
task: {magnitudes: [30, 60]}
controllers: [ibvs]
