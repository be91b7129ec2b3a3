# expect: 10:9: error: duplicate key 'period_ms' (first defined at line 9) | hint: each key may appear once in a mapping
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        period_ms: 20
        behaviours:
          Run: {initial: true, terminal: false}
