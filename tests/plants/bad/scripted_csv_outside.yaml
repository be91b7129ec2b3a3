# expect: outside.scenario.yaml:3:23: error: the CSV file must lie in the scenario's folder or below it | hint: copy it beside the scenario
redcube: 1
name: u
plant: {model: scripted, scenario: outside.scenario.yaml}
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
