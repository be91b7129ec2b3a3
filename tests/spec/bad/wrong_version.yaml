# expect: 2:10: error: redcube: Input should be 1
redcube: 2
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
