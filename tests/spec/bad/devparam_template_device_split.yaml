# expect: 14:51: error: device E1 of the template is bound to several devices in agent a2 | hint: bind each of the template's devices to one device
# The template's c1 reads its device E1's gain; the instance a2 binds E1's two buffers to two devices.
redcube: 1
name: presses
templates:
  press:
    meaning: a press, its force from its effector's gain
    agent:
      subsystems:
        c:
          kind: control
          period_ms: 10
          memory:
            g: {type: float, init: {device_param: E1.gain}}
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
            m: {from: E1, fields: {pos: {type: float, unit: m}}}
          outputs:
            y: {to: E1, fields: {force: {type: float, unit: N}}}
          behaviours:
            Run:
              initial: true
              terminal: false
              transitions:
                - target: y
                  set: {force: x.f}
devices:
  E1: &press
    kind: real_effector
    period_ms: 10
    inputs:
      force: {type: float, unit: N}
    outputs:
      pos: {type: float, unit: m}
    params: {gain: 2.5}
  E2: *press
  E3: *press
agents:
  a1:
    instance_of: press
  a2:
    instance_of: press
    patch:
      subsystems:
        e:
          inputs: {m: {from: E2}}
          outputs: {y: {to: E3}}
