# expect: 14:42: error: unknown name 'mdoe' | hint: did you mean 'mode'?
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
          x: {type: float, unit: m, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: mdoe == BUSY}
