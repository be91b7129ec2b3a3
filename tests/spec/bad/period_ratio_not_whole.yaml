# expect: 12:47: error: c's step (10 ms) / e's step (3 ms) is not a whole number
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
          n: {type: int, init: {period_ratio: [c, e]}}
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
        period_ms: 3
        inputs:
          cmd: {from: c.cmd}
        behaviours:
          Run: {initial: true, terminal: false}
