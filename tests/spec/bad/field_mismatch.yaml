# expect: 32:15: error: field 'v' is not in the peer 'c.cmd' | hint: 'c.cmd' has: u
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
          cmd:
            from: c.cmd
            fields:
              u: {type: float, unit: m}
              v: {type: float, unit: m}
        behaviours:
          Run: {initial: true, terminal: false}
