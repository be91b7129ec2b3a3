# expect: 11:24: error: number out of range: a number in a condition must be finite
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          A: {initial: -1e999 < 0, terminal: true}
