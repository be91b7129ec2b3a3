# expect: 18:28: warning: behaviour Above of c is unreachable: its initial condition never holds (memory that no behaviour writes: x = 0)
# x is never written, so it is always 0.0: Above can never be selected (and Below always is).
redcube: 1
name: fsm
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          mode: {type: enum, values: [FREE, BUSY], init: FREE}
          ready: {type: bool, init: false}
          x: {type: float, unit: m, init: 0.0}
          y: {type: float, unit: m, init: 0.0}
        behaviours:
          Below: {initial: x < 0.5, terminal: true}
          Above: {initial: x > 0.5, terminal: true}
