# expect: 28:23: error: 'c' has no output buffer 'cmnd' | hint: did you mean 'cmd'?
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
          cmd: {from: c.cmnd}
        behaviours:
          Run: {initial: true, terminal: false}
