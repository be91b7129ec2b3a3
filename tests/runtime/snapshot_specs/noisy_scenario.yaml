seed: 5
duration_s: 3
devices:
  S1:
    level: {random: {min: 0.0, max: 1.0, every_s: 0.002}}
