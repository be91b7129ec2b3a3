# expect: 15:17: error: 'downstream.c' has no input buffer 'in_y' | hint: did you mean 'in_x'?
# An output buffer names a buffer that the other agent's control subsystem does not have.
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
            to: downstream.c.in_y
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
              n: {type: int}
        behaviours:
          Run: {initial: true, terminal: false}
