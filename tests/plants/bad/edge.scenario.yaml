cubes:
  size_m: [0.05, 0.06]
  lateral_m: [-0.1, 0.1]
