# expect at run: 4:16: error: plant 'plants_for_tests:BadDeclare' raised KeyError while declaring its devices: 'lamps' | hint: this is a fault of the plant's code
redcube: 1
name: u
plant: {model: plants_for_tests:BadDeclare}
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
      lux: {type: float, unit: lx}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        behaviours:
          Run: {initial: true, terminal: false}
