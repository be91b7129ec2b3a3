# expect: lux_cr.csv:3:3: error: column 'lux': 'bright' is not a finite number (S1.lux is float [lx])
redcube: 1
name: u
plant: {model: scripted, scenario: cr.scenario.yaml}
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
