# Red targets among colours close to red: orange, magenta and pink must be left alone.
seed: 3
duration_s: 60
belt:
  speed_mps: {profile: random_walk, min: 0.05, max: 0.10}
cubes:
  spacing_m: [0.45, 0.70]
  size_m: [0.03, 0.06]
  yaw_deg: [0, 90]
  lateral_m: [-0.05, 0.05]
  colors:
    - {name: red,     rgb: [0.85, 0.10, 0.10], target: true,  weight: 3}
    - {name: green,   rgb: [0.10, 0.70, 0.20], target: false, weight: 1}
    - {name: blue,    rgb: [0.10, 0.25, 0.85], target: false, weight: 1}
    - {name: yellow,  rgb: [0.90, 0.85, 0.10], target: false, weight: 1}
    - {name: orange,  rgb: [0.95, 0.45, 0.05], target: false, weight: 1}
    - {name: magenta, rgb: [0.80, 0.10, 0.70], target: false, weight: 1}
    - {name: pink,    rgb: [0.95, 0.55, 0.65], target: false, weight: 1}
