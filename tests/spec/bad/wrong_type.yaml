# expect: 9:20: error: period_ms: Input should be a valid integer, unable to parse string as an integer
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
