# More red cubes than one arm can keep up with at the belt's top speed.
#
# The reference agent's pick cycle (one grasp to the next, the belt at 0.10 m/s and red
# cubes only, 0.12 m apart, so that a cube is always waiting: benchmarks/pick_cycle.py) is
# 3.0 s (median of 13 cycles on seed 1; 2.6 to 3.7 s): one arm keeps up with a red cube
# every 0.30 m of belt at most. Here cubes come every 0.15 m on average and 3 in 4 are red:
# a red cube every 0.20 m, every 2.0 s. specs/agent_a1.yaml alone binned 67, 60, 66, 61
# and 56 % of them on seeds 1-5 (62 % of 154; docs/reference-agent.md, "Two arms").
seed: 1
duration_s: 60
belt:
  speed_mps: {profile: constant, value: 0.10}
cubes:
  spacing_m: [0.12, 0.18]
  size_m: [0.03, 0.06]
  yaw_deg: [0, 90]
  lateral_m: [-0.05, 0.05]
  colors:
    - {name: red,    rgb: [0.85, 0.10, 0.10], target: true,  weight: 6}
    - {name: green,  rgb: [0.10, 0.70, 0.20], target: false, weight: 1}
    - {name: blue,   rgb: [0.10, 0.25, 0.85], target: false, weight: 1}
