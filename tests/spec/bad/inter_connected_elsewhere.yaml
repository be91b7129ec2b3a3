# expect: 32:25: error: 'upstream.c.out_x' is connected to 'downstream.c.in_x', not to 'downstream.c.again' | hint: a buffer has one peer: set its 'to' to downstream.c.again, o
# Two input buffers of one agent read the same output buffer of another agent.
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
          in_x: {from: upstream.c.out_x}
          again: {from: upstream.c.out_x}
        behaviours:
          Run: {initial: true, terminal: false}
