# expect: 13:33: error: channel 'E1.m_c': size 7 is not 6 (plant 'conveyor_cell' gives vector[6] [rad]) | hint: m_c: {type: vector, unit: rad, size: 6}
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
      m_c: {type: vector, size: 7, unit: rad}
      w_c: {type: float, unit: m}
  R1:
    kind: real_receptor
    period_ms: 40
    outputs:
      image: {type: image, shape: [480, 640, 3]}
    params: {width: 640, height: 480, fov_deg: 45}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        behaviours:
          Run: {initial: true, terminal: false}
