# expect: 4:36: error: scenario path is not usable: File name too long
redcube: 1
name: h
plant: {model: scripted, scenario: xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx.yaml}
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
