# The slowest belt of the task's range, and only the extreme cube sizes.
seed: 2
duration_s: 60
belt:
  speed_mps: {profile: constant, value: 0.05}
cubes:
  spacing_m: [0.45, 0.70]
  sizes_m: [0.03, 0.06]    # a discrete choice: smallest or largest cube, nothing between
  yaw_deg: [0, 90]
  lateral_m: [-0.05, 0.05]
  colors:
    - {name: red,    rgb: [0.85, 0.10, 0.10], target: true,  weight: 2}
    - {name: green,  rgb: [0.10, 0.70, 0.20], target: false, weight: 1}
    - {name: blue,   rgb: [0.10, 0.25, 0.85], target: false, weight: 1}
    - {name: yellow, rgb: [0.90, 0.85, 0.10], target: false, weight: 1}
