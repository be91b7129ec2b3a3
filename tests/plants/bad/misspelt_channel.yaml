# expect: 15:7: error: device 'S1' of plant 'plants_for_tests:Slow' gives no channel 'lx' | hint: did you mean 'lux'?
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
    kind: real_receptor
    period_ms: 100
    outputs:
      lx: {type: float, unit: lx}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        behaviours:
          Run: {initial: true, terminal: false}
