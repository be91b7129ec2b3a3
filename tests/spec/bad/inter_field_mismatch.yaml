# expect: 34:15: error: field 'n' is float [m] here but int in 'upstream.c.out_x'
# Both ends declare the field, with different types.
redcube: 1
name: pair
agents:
  upstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          w: {type: int, init: 0}
        outputs:
          out_x:
            to: downstream.c.in_x
            fields:
              n: {type: int}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: out_x
                set: {n: w}
  downstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        inputs:
          in_x:
            from: upstream.c.out_x
            fields:
              n: {type: float, unit: m}
        behaviours:
          Run: {initial: true, terminal: false}
