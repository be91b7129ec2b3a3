faults:
  frame_freeze: {rate_per_min: 1, duration_s: [0.5, 0.2]}
