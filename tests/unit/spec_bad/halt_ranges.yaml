name: halt_ranges
task: {magnitudes: [30, 60]}
controllers: [ibvs]
halt:
  converged_px: 0
  steady_window: 65
  max_iterations: 0
