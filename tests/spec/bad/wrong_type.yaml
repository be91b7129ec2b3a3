# expect: 9:20: error: period_ms: expected a whole number, got the text 'fast'
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: fast
        behaviours:
          Run: {initial: true, terminal: false}
