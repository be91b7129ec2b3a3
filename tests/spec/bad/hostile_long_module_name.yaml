# expect: 19:27: error: module 'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx…' cannot be a file beside the spec: File name too long
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          n: {type: int, init: 0}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: memory
                blocks:
                  - call: xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx:f
                    in: {value: n}
                set: {n: next}
