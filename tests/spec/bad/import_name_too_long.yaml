# expect: 19:27: error: binding 'long_import_blocks:f' does not resolve: module 'long_import_blocks' has no block 'f'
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
                  - call: long_import_blocks:f
                    in: {value: n}
                set: {n: next}
