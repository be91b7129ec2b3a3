# expect: 10:9: error: unknown key 'behavours' | hint: did you mean 'behaviours'?
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behavours: {}
        behaviours:
          Run: {initial: true, terminal: false}
