# expect: 7:5: error: give either 'arms' or 'arm': with 'arms' each arm has its own settings and container | hint: move these settings into each entry of 'arms'
redcube: 1
name: u
plant:
  model: conveyor_cell
  params:
    arm: {finger_force_n: 30}
    arms:
      E1: {}
      E2: {base: {xyz: [0.9, 0, 0]}, container: {pose: {xyz: [1.25, -0.15, 0]}}}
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
