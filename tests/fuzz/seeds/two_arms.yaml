# A conveyor cell of two arms and two cameras (docs/plants.md), its world with faults: one
# agent holds E1, another E2 (the cameras are declared, not read). Each arm's container is
# its device's parameter, in its own frame; each agent's c reads its own arm's.
redcube: 1
name: two_arms
description: Two arms and two cameras along one belt, each pair driven by an agent.

plant:
  model: conveyor_cell
  scenario: scenarios/faults_all.yaml
  params:
    arms:
      E1: {}
      E2:
        base: {xyz: [0.9, 0.0, 0.0]}
    cameras:
      R1: {}
      R2: {pose: {xyz: [0.65, 0.40, 0.55], rpy: [3.141592653589793, 0.0, 1.5707963267948966]}}
    belt: {pose: {xyz: [0.35, 0.40, 0.10]}, length: 2.0}

devices:
  E1: &arm
    kind: real_effector
    period_ms: 1
    inputs:
      m_dp: {type: vector, size: 6, unit: rad}
      w_e: {type: float, unit: m}
    outputs:
      m_c: {type: vector, size: 6, unit: rad}
      w_c: {type: float, unit: m}
    params: {container: {pose: {xyz: [0.35, -0.15, 0.0]}}}
  E2: *arm
  R1: &camera
    kind: real_receptor
    period_ms: 40
    outputs:
      image: {type: image, shape: [480, 640, 3]}
  R2: *camera

agents:
  a1:
    meaning: holds arm E1 where it stands, its gripper open
    subsystems:
      c:
        kind: control
        period_ms: 100
        memory:
          box: {type: pose, init: {device_param: E1.container.pose}}
        outputs:
          y_e:
            to: e.x_c
            fields:
              w: {type: float, unit: m}
        behaviours:
          Hold:
            initial: true
            terminal: true
            transitions:
              - target: y_e
                set: {w: {value: 0.085}}
      e:
        kind: virtual_effector
        period_ms: 100
        inputs:
          x_c: {from: c.y_e}
        outputs:
          y_E: {to: E1}
        behaviours:
          Pass:
            initial: true
            terminal: true
            transitions:
              - target: y_E
                set: {m_dp: {value: [0, 0, 0, 0, 0, 0]}, w_e: x_c.w}
  a2:
    meaning: holds arm E2 where it stands, its gripper open
    subsystems:
      c:
        kind: control
        period_ms: 100
        memory:
          box: {type: pose, init: {device_param: E2.container.pose}}
        outputs:
          y_e:
            to: e.x_c
            fields:
              w: {type: float, unit: m}
        behaviours:
          Hold:
            initial: true
            terminal: true
            transitions:
              - target: y_e
                set: {w: {value: 0.085}}
      e:
        kind: virtual_effector
        period_ms: 100
        inputs:
          x_c: {from: c.y_e}
        outputs:
          y_E: {to: E2}
        behaviours:
          Pass:
            initial: true
            terminal: true
            transitions:
              - target: y_E
                set: {m_dp: {value: [0, 0, 0, 0, 0, 0]}, w_e: x_c.w}
