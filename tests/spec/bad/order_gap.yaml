# expect: 7:7: error: initial conditions in c are not exhaustive: none of Behind, Ahead holds when x = 0, y = 0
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
          Behind: {initial: x < y, terminal: true, transitions: [{target: memory, set: {x: {value: 1.0}, y: {value: 2.0}}}]}
          Ahead: {initial: x > y, terminal: true}
