# expect: 9:20: error: period_ms: Input should be a valid integer, got a number with a fractional part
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
