# expect: 4:16: error: 'redcube.plants.registry:SourcePlant' is not a plant | hint: a plant is a class derived from redcube.plants.Plant
redcube: 1
name: u
plant: {model: "redcube.plants.registry:SourcePlant"}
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
