# expect: 12:11: error: device 'S1' of plant 'plants_for_tests:Slow' is a real receptor, not a real effector | hint: kind: real_receptor
redcube: 1
name: u
plant: {model: plants_for_tests:Slow}
devices:
  L1:
    kind: real_effector
    period_ms: 100
    inputs:
      on: {type: bool}
  S1:
    kind: real_effector
    inputs: {}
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
