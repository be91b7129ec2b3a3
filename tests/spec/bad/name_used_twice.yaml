# expect: 7:7: error: name 'c' is used twice
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
devices:
  c:
    kind: real_receptor
    period_ms: 10
    outputs:
      x: {type: float}
