seed: 0
duration_s: 60            # cubes are spawned during this window; the run continues until every cube has an outcome, capped at duration_s + 30
belt:
  speed_mps: {profile: random_walk, min: 0.05, max: 0.10}   # profile: constant (with value), random_walk, sine (with period_s), steps (with period_s)
cubes:
  spacing_m: [0.45, 0.70]  # distance along the belt between consecutive cubes
  size_m: [0.03, 0.06]     # edge length
  yaw_deg: [0, 90]
  lateral_m: [-0.05, 0.05] # offset from the belt's centre line
  colors:
    - {name: red,    rgb: [0.85, 0.10, 0.10], target: true,  weight: 2}
    - {name: green,  rgb: [0.10, 0.70, 0.20], target: false, weight: 1}
    - {name: blue,   rgb: [0.10, 0.25, 0.85], target: false, weight: 1}
    - {name: yellow, rgb: [0.90, 0.85, 0.10], target: false, weight: 1}
camera:
  noise_std: 0.0           # Gaussian pixel noise, 0–255 scale
  dropout: 0.0             # probability that a frame is lost
