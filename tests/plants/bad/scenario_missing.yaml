# expect: 4:36: error: scenario file 'nowhere.yaml' not found | hint: looked for {here}/nowhere.yaml
redcube: 1
name: u
plant: {model: scripted, scenario: nowhere.yaml}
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
