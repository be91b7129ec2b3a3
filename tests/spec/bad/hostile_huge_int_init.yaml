# expect: 12:32: error: number of 60 characters: too long to be meant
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
          n: {type: int, init: 999999999999999999999999999999999999999999999999999999999999}
          x: {type: float, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
