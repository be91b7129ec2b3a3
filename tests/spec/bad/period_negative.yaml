# expect: 9:20: error: period_ms: must be more than 0, not -5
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
