# expect: 4:16: error: plant 'plants_for_tests:Slo' does not resolve: module 'plants_for_tests' has no 'Slo' | hint: did you mean 'Slow'?
redcube: 1
name: u
plant: {model: plants_for_tests:Slo}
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
