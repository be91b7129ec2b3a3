# expect: 15:30: error: integer out of range: a number in a condition is below 2^63 in size
redcube: 1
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
          Run: {initial: n > 1180591620717411303424, terminal: false}
