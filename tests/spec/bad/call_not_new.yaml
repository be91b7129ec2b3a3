# expect: 14:42: error: calling 'abs()' is not allowed: the only predicate function is new(buffer)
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
          Run: {initial: true, terminal: abs(x) > 1}
