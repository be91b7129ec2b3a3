# expect: 24:27: error: binding 'redcube.agents.a1.control.regulator' is not of the form package.module:function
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
                  - call: redcube.agents.a1.control.regulator
                set: {u: w}
      e:
        kind: virtual_effector
        period_ms: 1
        inputs:
          cmd: {from: c.cmd}
        behaviours:
          Run: {initial: true, terminal: false}
