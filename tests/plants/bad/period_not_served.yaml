# expect: 8:16: error: plant 'plants_for_tests:Slow' serves device 'L1' every 100 ms, not every 50 ms | hint: period_ms: 100
redcube: 1
name: u
plant: {model: plants_for_tests:Slow}
devices:
  L1:
    kind: real_effector
    period_ms: 50
    inputs:
      on: {type: bool}
  S1:
    kind: real_receptor
    period_ms: 100
    outputs:
      lux: {type: float, unit: lx}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        behaviours:
          Run: {initial: true, terminal: false}
