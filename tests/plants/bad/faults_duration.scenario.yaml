duration_s: 20
faults:
  belt_stop:
    at: [5]
    duration_s: [2, 30]
