# expect: 11:58: error: initial value: expected one of FREE, BUSY, got 'IDLE'
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          mode: {type: enum, values: [FREE, BUSY], init: IDLE}
          x: {type: float, unit: m, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
