# expect: 4:16: error: plant model 'a:b:c' is neither a plant's name nor module:Class | hint: e.g. conveyor_cell, scripted, or myplant:Room for myplant.py beside the spec
redcube: 1
name: u
plant: {model: 'a:b:c'}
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
