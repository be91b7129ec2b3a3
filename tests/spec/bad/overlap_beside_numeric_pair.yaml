# expect: 20:22: error: initial conditions of Off and On in c are not mutually exclusive: both hold when level = 1.8, mode = DARK
redcube: 1
name: lamp
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          mode: {type: enum, values: [DARK, LIT, BLINK], init: DARK}
          level: {type: float, init: 0.0}
          limit: {type: float, init: 0.8}
        behaviours:
          Off:
            initial: mode == DARK
            terminal: true
            transitions: [{target: memory, set: {mode: {value: LIT}, level: {value: 1.0}}}]
          On:
            initial: mode == LIT or level > 0.8
            terminal: true
            transitions: [{target: memory, set: {mode: {value: BLINK}}}]
          Blink:
            initial: mode == BLINK and level <= limit
            terminal: steps >= 10
            transitions: [{target: memory, set: {mode: {value: DARK}, level: {value: 0.0}}}]
