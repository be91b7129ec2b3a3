# expect: 21:17: error: a virtual receptor exchanges data only inside its agent: only control subsystems have buffers to other agents | hint: connect it to the control subsystem of agent 'upstream', and
# A virtual receptor sends to another agent's control subsystem: it may talk only to its
# own agent's control subsystem.
redcube: 1
name: pair
agents:
  upstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
      r:
        kind: virtual_receptor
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
          in_x: {from: upstream.r.out_x}
        behaviours:
          Run: {initial: true, terminal: false}
