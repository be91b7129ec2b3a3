# expect: 2:10: error: the format version is the number 1, not a boolean
redcube: true
name: h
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
