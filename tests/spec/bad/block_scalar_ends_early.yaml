# expect: 16:22: error: syntax error in condition: it ends too early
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
            terminal: |
              mode ==
          Other: {initial: mode == B, terminal: true}
