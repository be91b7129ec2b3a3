# expect: 12:14: error: a vector field needs 'size'
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          mode: {type: enum, values: [FREE, BUSY], init: FREE}
          x: {type: vector, unit: m}
        behaviours:
          Run: {initial: true, terminal: false}
