# Every fault of the world: most at a moderate rate, two at given times (docs/plant.md, "Faults").
seed: 0
duration_s: 60
belt:
  speed_mps: {profile: random_walk, min: 0.05, max: 0.10}
cubes:
  spacing_m: [0.45, 0.70]
  size_m: [0.03, 0.06]
  yaw_deg: [0, 90]
  lateral_m: [-0.05, 0.05]
  colors:
    - {name: red,    rgb: [0.85, 0.10, 0.10], target: true,  weight: 2}
    - {name: green,  rgb: [0.10, 0.70, 0.20], target: false, weight: 1}
    - {name: blue,   rgb: [0.10, 0.25, 0.85], target: false, weight: 1}
    - {name: yellow, rgb: [0.90, 0.85, 0.10], target: false, weight: 1}
faults:
  camera_blackout: {rate_per_min: 1, duration_s: [1.0, 2.0]}    # black frames
  frame_freeze: {rate_per_min: 2, duration_s: [0.3, 1.0]}       # the last frame again
  gripper_slip: {at: [5.0, 20.5], after_s: [0.05, 0.15]}       # falls while being lifted
  belt_stop: {rate_per_min: 1, duration_s: [2.0, 4.0]}          # speed 0, then on
  belt_jerk: {rate_per_min: 2, duration_s: [0.2, 0.5], speed_change_mps: [-0.04, 0.04]}
  cube_knock: {at: [12.0], distance_m: 0.02}       # pushed sideways
