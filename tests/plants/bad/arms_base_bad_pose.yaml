# expect: 29:20: error: arm base: xyz must be a list of 3 numbers
redcube: 1
name: u
plant:
  model: conveyor_cell
  params:
    arms:
      E1: {container: {pose: {xyz: [-0.3, -0.6, 0]}}}
      E2: {container: {pose: {xyz: [0.6, -0.6, 0]}}}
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
  E2:
    kind: real_effector
    period_ms: 1
    inputs:
      m_dp: {type: vector, size: 6, unit: rad}
      w_e: {type: float, unit: m}
    outputs:
      m_c: {type: vector, size: 6, unit: rad}
      w_c: {type: float, unit: m}
    params: {base: {xyz: [1.2, 0.0]}}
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
