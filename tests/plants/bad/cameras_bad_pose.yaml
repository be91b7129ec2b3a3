# expect: 9:18: error: camera pose: xyz must be a list of 3 numbers
redcube: 1
name: u
plant:
  model: conveyor_cell
  params:
    cameras:
      R1: {}
      R2: {pose: {xyz: [0.65, 0.40], rpy_deg: [180, 0, 90]}}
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
