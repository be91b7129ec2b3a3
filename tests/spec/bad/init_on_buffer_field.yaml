# expect: 11:48: error: only memory fields have an initial value | hint: a buffer or a device channel starts empty
redcube: 1
name: u
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        outputs:
          y: {to: e.x, fields: {v: {type: int, init: 3}}}
        behaviours:
          Run: {initial: true, terminal: false}
      e:
        kind: virtual_effector
        period_ms: 10
        inputs: {x: {from: c.y}}
        behaviours:
          Run: {initial: true, terminal: false}
