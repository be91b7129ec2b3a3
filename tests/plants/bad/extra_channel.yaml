# expect: 15:7: error: device 'E1' of plant 'conveyor_cell' gives no channel 'force' | hint: it gives: m_c, w_c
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
      force: {type: float, unit: N}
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
