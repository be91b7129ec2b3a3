# expect: 20:33: error: module 'redcube.cli.__main__' is private: a block module's name may not start with '_'
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          v: {type: vector, size: 3}
          n: {type: int, init: 0}
          x: {type: float, init: 0.0}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: memory
                blocks: [{call: "redcube.cli.__main__:app", in: {value: n}}]
                set: {n: next}
