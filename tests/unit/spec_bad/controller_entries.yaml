name: controller_entries
task: {magnitudes: [30, 60]}
controllers:
  - ibvs
  - {name: ibvs, law: ibvs, options: {interaction: desired}}
  - {name: v2, law: ibsv}
  - {name: v3, law: ibvs, options: {interaction: middle}}
  - {name: v4, law: ibvs, options: {homography: refined}}
  - {name: v5, law: pcsh, options: {angle_points: [1, 1]}}
  - {name: v6}
  - {name: v7, law: hvs, plugin: libx.so}
