# expect: 9:20: error: period_ms: expected a whole number, got the boolean true
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: true
        memory:
          v: {type: vector, size: 3}
          n: {type: int, init: 0}
          x: {type: float, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
