# expect: 9:20: error: period_ms: must be more than 0, not 0
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 0
        behaviours:
          Run: {initial: true, terminal: false}
