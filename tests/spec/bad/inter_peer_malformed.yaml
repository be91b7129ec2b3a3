# expect: 12:24: error: peer 'downstream.c.out_x.n' is not SUBSYSTEM.BUFFER, AGENT.SUBSYSTEM.BUFFER or DEVICE
# A peer with four parts.
redcube: 1
name: pair
agents:
  upstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        inputs:
          in_x: {from: downstream.c.out_x.n}
        behaviours:
          Run: {initial: true, terminal: false}
  downstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
