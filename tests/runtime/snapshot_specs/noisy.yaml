redcube: 1
name: noisy
plant:
  model: scripted
  scenario: noisy_scenario.yaml
devices:
  S1:
    kind: real_receptor
    period_ms: 20
    outputs:
      level: {type: float}
  A1:
    kind: real_effector
    period_ms: 20
    inputs:
      level: {type: float}
agents:
  a:
    subsystems:
      r:
        kind: virtual_receptor
        period_ms: 20
        inputs:
          x_S: {from: S1}
        outputs:
          y_c:
            to: c.x_r
            fields:
              level: {type: float}
        behaviours:
          Sense:
            initial: true
            terminal: false
            transitions:
              - target: y_c
                set: {level: x_S.level}
      c:
        kind: control
        period_ms: 40
        memory:
          last: {type: float, init: 0.0}
        inputs:
          x_r: {from: r.y_c}
        outputs:
          y_e:
            to: e.x_c
            fields:
              level: {type: float}
        behaviours:
          Wait:
            initial: not new(x_r)
            terminal: true
          Take:
            initial: new(x_r)
            terminal: true
            transitions:
              - target: memory
                set: {last: x_r.level}
              - target: y_e
                set: {level: x_r.level}
      e:
        kind: virtual_effector
        period_ms: 20
        inputs:
          x_c: {from: c.y_e}
        outputs:
          y_A:
            to: A1
            fields:
              level: {type: float}
        behaviours:
          Idle:
            initial: not new(x_c)
            terminal: true
          Drive:
            initial: new(x_c)
            terminal: true
            transitions:
              - target: y_A
                set: {level: x_c.level}
