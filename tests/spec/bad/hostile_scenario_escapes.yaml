# expect: 4:36: error: the scenario file must lie in the spec's folder or below it
redcube: 1
name: h
plant: {model: scripted, scenario: ../../../../etc/fstab.yaml}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          v: {type: vector, size: 3}
          n: {type: int, init: 0}
          x: {type: float, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
