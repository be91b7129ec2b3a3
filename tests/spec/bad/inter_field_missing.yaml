# expect: 35:15: error: field 'm' of the peer 'upstream.c.out_x' is missing here
# The input end lacks a field that the output end of the other agent sends.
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
              m: {type: int}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: out_x
                set: {n: w, m: w}
  downstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        inputs:
          in_x:
            from: upstream.c.out_x
            fields:
              n: {type: int}
        behaviours:
          Run: {initial: true, terminal: false}
