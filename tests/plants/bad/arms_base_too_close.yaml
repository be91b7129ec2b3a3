# expect: 29:20: error: arm E2's base stands 0.316 m from arm E1's: arms must stand at least 0.40 m apart (where their shoulders turn) | hint: move the arm's base further from the other arm or the container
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
    params: {base: {xyz: [0.3, 0.1, 0]}}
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
