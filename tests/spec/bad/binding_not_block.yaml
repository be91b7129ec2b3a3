# expect: 24:27: error: 'redcube.spec.types:literal' is not a transition block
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
                  - call: redcube.spec.types:literal
                set: {u: w}
      e:
        kind: virtual_effector
        period_ms: 1
        inputs:
          cmd: {from: c.cmd}
        behaviours:
          Run: {initial: true, terminal: false}
