# expect: faults_key.scenario.yaml:2:32: error: unknown key 'speed_chnge_mps' | hint: did you mean 'speed_change_mps'?
redcube: 1
name: u
plant: {model: conveyor_cell, scenario: faults_key.scenario.yaml}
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
    params: {width: 640, height: 480, fov_deg: 45}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        behaviours:
          Run: {initial: true, terminal: false}
