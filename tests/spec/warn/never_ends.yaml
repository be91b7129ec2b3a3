# expect: 14:51: warning: behaviour Idle of c can never end: selected when mode = FREE, its terminal condition cannot hold, since it does not change what that condition reads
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
          Idle: {initial: mode == FREE, terminal: mode == BUSY}
          Place: {initial: mode == BUSY, terminal: true, transitions: [{target: memory, set: {mode: {value: BUSY}, ready: {value: true}}}]}
