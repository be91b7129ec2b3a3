# expect: 29:25: error: 'c.cmd' is connected to 'e.cmd', not to 'e.again' | hint: set its 'to' to e.again, or give 'c' another buffer for 'e.again'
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
          again: {from: c.cmd}
        behaviours:
          Run: {initial: true, terminal: false}
