# expect: 29:24: error: virtual effectors and receptors exchange data only with their control subsystem
redcube: 1
name: pair
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          w: {type: float, unit: m, init: 0.0}
        outputs:
          cmd:
            to: e.cmd
            fields:
              u: {type: float, unit: m}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: cmd
                set: {u: w}
      e:
        kind: virtual_effector
        period_ms: 1
        inputs:
          cmd: {from: c.cmd}
          seen: {from: r.out}
        behaviours:
          Run: {initial: true, terminal: false}
      r:
        kind: virtual_receptor
        period_ms: 5
        outputs:
          out:
            to: e.seen
            fields:
              x: {type: float}
        behaviours:
          Run: {initial: true, terminal: false}
