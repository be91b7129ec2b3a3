# expect: 11:11: error: 't' is a built-in name of conditions and blocks (the time)
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          t: {type: enum, values: [A, B], init: A}
        behaviours:
          One:
            initial: t == A
            terminal: true
            transitions:
              - {target: memory, set: {t: {value: B}}}
          Two: {initial: t == B, terminal: true}
