# expect: 15:17: error: 'upstream' is this buffer's own agent | hint: write e.in_x: a buffer of the same agent is named SUBSYSTEM.
# A buffer of the same agent is written with the agent's name: refused, with the short form.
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
            to: upstream.e.in_x
            fields:
              n: {type: int}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: out_x
                set: {n: w}
      e:
        kind: virtual_effector
        period_ms: 10
        inputs:
          in_x: {from: c.out_x}
        behaviours:
          Run: {initial: true, terminal: false}
