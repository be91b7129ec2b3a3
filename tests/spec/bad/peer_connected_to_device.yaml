# expect: 19:23: error: 'e.drive' is connected to 'arm', not to 'c.pos' | hint: or give 'e' another buffer for 'c.pos'
redcube: 1
name: pair
devices:
  arm:
    kind: real_effector
    period_ms: 1
    inputs:
      u: {type: float, unit: m}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          w: {type: float, unit: m, init: 0.0}
        inputs:
          pos: {from: e.drive}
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
        outputs:
          drive: {to: arm}
        behaviours:
          Run: {initial: true, terminal: false}
