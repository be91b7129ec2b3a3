faults:
  gripper_slip: {rate_per_min: 1, at: [4]}
