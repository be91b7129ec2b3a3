# expect: 4:41: error: the scripted plant reads no parameter 'gain' | hint: its timelines are in the scenario file (plant.scenario)
redcube: 1
name: u
plant: {model: scripted, params: {gain: 2}}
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
