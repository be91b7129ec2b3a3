# expect: 16:23: error: 'C' is not a value of enum{A, B}
redcube: 1
name: ml
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          mode: {type: enum, values: [A, B], init: A}
        behaviours:
          Run:
            initial: mode == A
            terminal: mode == B or
              mode == C
          Other: {initial: mode == B, terminal: true}
