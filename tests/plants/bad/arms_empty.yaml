# expect: 7:11: error: arms: name at least one arm | hint: arms: {E1: {}}
redcube: 1
name: u
plant:
  model: conveyor_cell
  params:
    arms: {}
devices:
  E1:
    kind: real_effector
    period_ms: 1
    inputs:
      m_dp: {type: vector, size: 6, unit: rad}
      w_e: {type: float, unit: m}
    outputs:
      m_c: {type: vector, size: 6, unit: rad}
      w_c: {type: float, unit: m}
  R1:
    kind: real_receptor
    period_ms: 40
    outputs:
      image: {type: image, shape: [480, 640, 3]}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        behaviours:
          Run: {initial: true, terminal: false}
