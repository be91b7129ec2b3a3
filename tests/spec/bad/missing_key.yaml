# expect: 7:7: error: missing required key 'period_ms' in 'c'
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        behaviours:
          Run: {initial: true, terminal: false}
