# expect: 9:20: error: period_ms: expected a whole number, got 2.5, which has a fractional part
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 2.5
        behaviours:
          Run: {initial: true, terminal: false}
