# expect: 13:42: error: name 'ｘ' has letters outside ASCII
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          x: {type: float, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: ｘ > 1.0}
