# expect: 5:14: error: value: 1e+308 is out of range (at most 1e9 in size)
redcube: 1
name: h
assumptions:
  v: {value: 1.0e308, unit: m/s, travel_per_step: [c]}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          A: {initial: true, terminal: false}
