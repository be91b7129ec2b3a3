faults:
  cube_knock: {at: [3, 70], distance_m: 0.02}
