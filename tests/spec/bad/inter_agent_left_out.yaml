# expect: 31:24: error: unknown subsystem 'c' in this agent | hint: 'c' is a subsystem of agent 'upstream': write upstream.c.out
# A peer in another agent written without the agent's name.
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
            to: downstream.d.in_x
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
      d:
        kind: control
        period_ms: 10
        inputs:
          in_x: {from: c.out_x}
        behaviours:
          Run: {initial: true, terminal: false}
