# expect: 37:24: error: a virtual effector exchanges data only inside its agent: only control subsystems have buffers to other agents | hint: connect it to the control subsystem of agent 'downstream', a
# A control subsystem sends to another agent's virtual effector: only control subsystems
# have buffers to other agents (reported once, at the virtual effector).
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
            to: downstream.e.in_x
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
        behaviours:
          Run: {initial: true, terminal: false}
      e:
        kind: virtual_effector
        period_ms: 10
        inputs:
          in_x: {from: upstream.c.out_x}
        behaviours:
          Run: {initial: true, terminal: false}
