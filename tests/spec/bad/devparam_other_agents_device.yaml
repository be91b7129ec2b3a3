# expect: 25:49: error: device E2 is not a device of agent a1: it is agent a2's | hint: a subsystem reads the parameters of its own agent's devices (E1)
# A control subsystem reads a parameter of another agent's device.
redcube: 1
name: press
devices:
  E1:
    kind: real_effector
    period_ms: 10
    inputs:
      force: {type: float, unit: N}
    params: {gain: 2.5, limit: 40.0}
  E2:
    kind: real_effector
    period_ms: 10
    inputs:
      force: {type: float, unit: N}
    params: {gain: 1.5, limit: 30.0}
agents:
  a1:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          g: {type: float, init: {device_param: E2.gain}}
        outputs:
          y: {to: e.x, fields: {f: {type: float}}}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: y
                set: {f: g}
      e:
        kind: virtual_effector
        period_ms: 10
        inputs:
          x: {from: c.y, fields: {f: {type: float}}}
        outputs:
          y: {to: E1, fields: {force: {type: float, unit: N}}}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: y
                set: {force: x.f}
  a2:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          g: {type: float, init: 1.0}
        outputs:
          y: {to: e.x, fields: {f: {type: float}}}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: y
                set: {f: g}
      e:
        kind: virtual_effector
        period_ms: 10
        inputs:
          x: {from: c.y, fields: {f: {type: float}}}
        outputs:
          y: {to: E2, fields: {force: {type: float, unit: N}}}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: y
                set: {force: x.f}
