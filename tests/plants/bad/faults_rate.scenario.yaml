duration_s: 60
faults:
  camera_blackout: {rate_per_min: 30, duration_s: [1.0, 2.0]}
