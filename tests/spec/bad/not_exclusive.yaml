# expect: 15:27: error: initial conditions of Idle and Pick in c are not mutually exclusive: both hold when mode = FREE, ready = false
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
          Pick: {initial: mode == FREE or ready, terminal: true, transitions: [{target: memory, set: {mode: {value: BUSY}, ready: {value: true}}}]}
          Place: {initial: mode == BUSY and not ready, terminal: true, transitions: [{target: memory, set: {mode: {value: BUSY}, ready: {value: true}}}]}
