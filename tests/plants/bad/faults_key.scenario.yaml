faults:
  belt_jerk: {rate_per_min: 1, speed_chnge_mps: 0.02}
