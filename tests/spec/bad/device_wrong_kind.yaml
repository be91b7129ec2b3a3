# expect: 35:25: error: real receptor 'cam' can be reached only by a virtual receptor, not by a virtual effector
redcube: 1
name: pair
devices:
  cam:
    kind: real_receptor
    period_ms: 40
    outputs:
      img: {type: image, shape: [48, 64, 3]}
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
          frame: {from: cam}
        behaviours:
          Run: {initial: true, terminal: false}
