# expect: 17:26: warning: not provable: initial conditions of Near and Far in c are not mutually exclusive: both hold when x < y, x = 0, y = -1 | hint: redcube cannot tell whether that situation can occur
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
          Near: {initial: x < y and y < 0, terminal: true}
          Far: {initial: x >= 0, terminal: true}
          Other: {initial: x < 0 and not (x < y and y < 0), terminal: true}
