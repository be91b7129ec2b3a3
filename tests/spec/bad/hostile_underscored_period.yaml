# expect: 9:20: error: '1_0' has an underscore
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 1_0
        memory:
          v: {type: vector, size: 3}
          n: {type: int, init: 0}
          x: {type: float, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
