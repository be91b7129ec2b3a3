# expect: 12:24: error: 'downstream.r' is a virtual receptor of agent 'downstream': only control subsystems have buffers to other agents | hint: virtual effectors and receptors stay private to their agent:
# A control subsystem reads another agent's virtual receptor, which does not send to it.
redcube: 1
name: pair
agents:
  upstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        inputs:
          in_x: {from: downstream.r.y}
        behaviours:
          Run: {initial: true, terminal: false}
  downstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        inputs:
          x: {from: r.y}
        behaviours:
          Run: {initial: true, terminal: false}
      r:
        kind: virtual_receptor
        period_ms: 10
        memory:
          w: {type: int, init: 0}
        outputs:
          y:
            to: c.x
            fields:
              n: {type: int}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: y
                set: {n: w}
