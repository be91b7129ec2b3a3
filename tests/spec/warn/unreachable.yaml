# expect: 16:28: warning: behaviour Never of c is unreachable: its initial condition never holds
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
          Idle: {initial: mode == FREE, terminal: true, transitions: [{target: memory, set: {mode: {value: BUSY}, ready: {value: true}}}]}
          Place: {initial: mode == BUSY, terminal: true, transitions: [{target: memory, set: {mode: {value: BUSY}, ready: {value: true}}}]}
          Never: {initial: ready and not ready, terminal: true, transitions: [{target: memory, set: {mode: {value: BUSY}, ready: {value: true}}}]}
