# expect: 7:7: error: initial conditions in c are not exhaustive: none of Idle, Place holds when mode = FREE, ready = true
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
        behaviours:
          Idle: {initial: mode == FREE and not ready, terminal: true, transitions: [{target: memory, set: {mode: {value: BUSY}, ready: {value: true}}}]}
          Place: {initial: mode == BUSY, terminal: true, transitions: [{target: memory, set: {mode: {value: BUSY}, ready: {value: true}}}]}
