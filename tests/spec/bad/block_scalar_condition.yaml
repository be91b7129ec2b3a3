# expect: 17:15: error: unknown name 'mdoe'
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
            terminal: >-
              mode == B and
              mdoe == A
          Other: {initial: mode == B, terminal: true}
