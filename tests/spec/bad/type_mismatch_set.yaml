# expect: 23:26: error: field 'u' is float [m] but 'w' is bool
redcube: 1
name: pair
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          w: {type: bool, init: false}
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
        behaviours:
          Run: {initial: true, terminal: false}
