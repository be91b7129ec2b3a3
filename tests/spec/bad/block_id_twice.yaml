# expect: 26:21: error: block id 'scale' is used twice in behaviour 'Run'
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
                blocks:
                  - call: blocks:scale
                    in: {x: w}
                  - call: blocks:scale
                    in: {x: w}
                    out: {y: y2}
                set: {u: y}
      e:
        kind: virtual_effector
        period_ms: 1
        inputs:
          cmd: {from: c.cmd}
        behaviours:
          Run: {initial: true, terminal: false}
