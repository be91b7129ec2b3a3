# expect: 14:51: error: 'DONE' is not a value of enum{FREE, BUSY}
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
          Run: {initial: true, terminal: "mode == 'DONE'"}
