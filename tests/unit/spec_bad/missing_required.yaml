name: missing_required
controller: [ibvs]
