# expect: 9:36: error: only memory fields have an initial value | hint: a buffer or a device channel starts empty
redcube: 1
name: u
devices:
  L1:
    kind: real_effector
    period_ms: 10
    inputs:
      on: {type: bool, meaning: x, init: true}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        outputs:
          y: {to: e.x, fields: {on: {type: bool}}}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - {target: y, set: {on: {value: true}}}
      e:
        kind: virtual_effector
        period_ms: 10
        inputs: {x: {from: c.y}}
        outputs: {y_L: {to: L1}}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - {target: y_L, set: {on: x.on}}
