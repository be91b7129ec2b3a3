# expect: 9:20: error: period_ms: Input should be greater than 0
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: -5
        behaviours:
          Run: {initial: true, terminal: false}
