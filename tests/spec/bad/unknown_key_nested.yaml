# expect: 12:28: error: unknown key 'unti' | hint: did you mean 'unit'?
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
          x: {type: float, unti: m, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
