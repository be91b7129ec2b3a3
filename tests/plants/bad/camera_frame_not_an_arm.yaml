# expect: 21:93: error: camera R1's pose is given in the frame of 'E2', which is not an arm of the cell | hint: its arms: E1
redcube: 1
name: u
plant: {model: conveyor_cell}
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
    params: {container: {pose: {xyz: [0.35, -0.15, 0.0]}}}
  R1:
    kind: real_receptor
    period_ms: 40
    outputs:
      image: {type: image, shape: [480, 640, 3]}
    params: {width: 640, height: 480, fov_deg: 45, pose: {xyz: [-0.25, 0.40, 0.55]}, frame: E2}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        behaviours:
          Run: {initial: true, terminal: false}
