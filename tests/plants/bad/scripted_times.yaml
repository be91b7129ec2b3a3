# expect: times.scenario.yaml:6:15: error: step times must increase strictly: 1.0 after 2.0
redcube: 1
name: u
plant: {model: scripted, scenario: times.scenario.yaml}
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
