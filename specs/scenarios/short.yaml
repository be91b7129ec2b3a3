# A few cubes in about 15 s of spawning, for a quick end-to-end run.
seed: 14
duration_s: 15
belt:
  speed_mps: {profile: sine, min: 0.06, max: 0.10, period_s: 10}
cubes:
  spacing_m: [0.45, 0.55]
  size_m: [0.035, 0.055]
  yaw_deg: [0, 90]
  lateral_m: [-0.04, 0.04]
  colors:
    - {name: red,    rgb: [0.85, 0.10, 0.10], target: true,  weight: 3}
    - {name: green,  rgb: [0.10, 0.70, 0.20], target: false, weight: 1}
    - {name: blue,   rgb: [0.10, 0.25, 0.85], target: false, weight: 1}
