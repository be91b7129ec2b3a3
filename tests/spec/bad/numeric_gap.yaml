# expect: 7:7: error: initial conditions in c are not exhaustive: none of Below, Above holds when x = 0.5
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
          Below: {initial: x < 0.5, terminal: true, transitions: [{target: memory, set: {x: {value: 1.0}}}]}
          Above: {initial: x > 0.5, terminal: true}
