# expect: 12:32: error: integer 18446744073709551616 is out of range (below 2^63 in size)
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
          n: {type: int, init: 18446744073709551616}
          x: {type: float, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
