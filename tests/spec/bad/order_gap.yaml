# expect: 7:7: warning: not provable: initial conditions in c are not exhaustive: none of Behind, Ahead holds when x = y | hint: since it does not decide comparisons between two numeric names by value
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
          Behind: {initial: x < y, terminal: true}
          Ahead: {initial: x > y, terminal: true}
