# expect: 4:49: error: plant 'plants_for_tests:Slow' reads no scenario file | hint: remove 'scenario'
redcube: 1
name: u
plant: {model: plants_for_tests:Slow, scenario: times.scenario.yaml}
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
