# expect: 44:17: error: device 'belt' is bound by agent 'upstream' already (by upstream.e.cmd) | hint: a device belongs to one agent: bind it from that agent's vir
# Two agents drive the same device: a device belongs to one agent.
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
      e:
        kind: virtual_effector
        period_ms: 10
        memory:
          w: {type: int, init: 0}
        outputs:
          cmd:
            to: belt
            fields:
              speed: {type: int}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: cmd
                set: {speed: w}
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
        memory:
          w: {type: int, init: 0}
        outputs:
          cmd:
            to: belt
            fields:
              speed: {type: int}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: cmd
                set: {speed: w}
devices:
  belt:
    kind: real_effector
    period_ms: 10
    inputs:
      speed: {type: int}
