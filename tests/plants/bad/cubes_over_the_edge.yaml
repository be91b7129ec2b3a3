# expect: edge.scenario.yaml:3:14: error: cubes would reach 0.142 m from the belt's centre line (largest lateral offset plus half the largest cube's diagonal), beyond its half-width 0.120 m | hint: make the lateral offsets or the cube sizes smaller
redcube: 1
name: u
plant: {model: conveyor_cell, scenario: edge.scenario.yaml}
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
