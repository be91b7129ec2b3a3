# expect: 11:35: error: size: must be at most 4096, not 1000000000000
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          v: {type: vector, size: 1000000000000}
          n: {type: int, init: 0}
          x: {type: float, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
