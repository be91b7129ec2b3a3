# The reference agent on another arm: a 7-joint Franka Panda, with its own fingers.
#
# The agent a1 is an instance of the template `picker` of agent_a1.yaml — the reference
# design itself, with no parameters and no patch. Only the real effector's parameters
# differ (its `robot`: URDF, joints, fingers, TCP, gear ratios, home pose): e1_1 reads the
# arm from them ({device_param: robot}), so its joint vectors have 7 elements, its
# kinematics are the Panda's, and the plant builds the Panda. Everything else — c1, r1_1,
# e1_1's behaviours and blocks, the camera, the belt, the container — is the reference's
# (tests/e2e/test_panda_arm.py checks that).
redcube: 1
name: red_cube_picker_panda
description: >
  The reference red-cube picker on a 7-joint Franka Panda arm with its two fingers: picks the
  red cubes that ride a conveyor, seen by one RGB camera, carries each over a container and
  releases it there.

templates:
  picker: {file: agent_a1.yaml}

assumptions:
  belt_speed_max:
    value: 0.1
    unit: m/s
    meaning: the belt's highest speed (not controlled by the system)
    travel_per_step: [r1_1]
  tip_speed_max:
    value: 1.0
    unit: m/s
    meaning: the highest speed of the manipulator's tip (assumption 7)
    travel_per_step: [e1_1, c1]

plant:
  model: conveyor_cell
  scenario: scenarios/default.yaml

devices:
  E1:
    kind: real_effector
    period_ms: 1
    symbol: E_1
    meaning: the arm with its two-finger gripper, under joint position servos
    inputs:
      m_dp:
        type: vector
        size: {device_param: robot.joints}
        unit: rad
        symbol: "m_{d'}"
        meaning: "desired increments of the motor shaft positions"
      w_e:
        type: float
        unit: m
        symbol: "w_e"
        meaning: "gripper opening to command"
    outputs:
      m_c:
        type: vector
        size: {device_param: robot.joints}
        unit: rad
        symbol: "m_c"
        meaning: "current motor shaft positions"
      w_c:
        type: float
        unit: m
        symbol: w_c
        meaning: measured gripper opening
        extension: lets the agent tell a grasp that closed on nothing
    params:
      # A Franka Panda (PyBullet's model) with its own two fingers, instead of the reference
      # arm: 7 joints, so m_dp, m_c and e1_1's joint vectors have 7 elements. The TCP, where
      # c1 puts the cube's centre, is 15 mm beyond the Panda's grasp target, 4 mm short of
      # the fingertips: its fingers are shorter than the reference's, and with the cube's
      # centre at the grasp target the hand's underside (35 mm above it) came down on the
      # top of a tall cube. It is turned half a turn about its z, so that at the home pose
      # (TCP at (-0.05, 0.40, 0.30) pointing down, its x along world +x, like the
      # reference's) the last joint stands near the middle of its range. The
      # model's inertias are placeholders (0.1 kg m^2 on every link), so the plant computes
      # them from the links' shapes and masses.
      robot:
        urdf: "pybullet_data:franka_panda/panda.urdf"
        joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5,
                 panda_joint6, panda_joint7]
        fingers: [panda_finger_joint1, panda_finger_joint2]
        tcp: panda_grasptarget
        tcp_offset: {xyz: [0, 0, 0.015], rpy_deg: [0, 0, 180]}
        gear_ratios: [100, 100, 100, 100, 100, 100, 100]
        home: [1.795, -0.4306, -0.0947, -2.542, -0.0461, 2.1127, -0.6235]
        base: identity
        inertia: shapes
      # the reference's container (agent_a1.yaml)
      container:
        pose: {xyz: [0.35, -0.15, 0.0], rpy: [0, 0, 0]}
  R1:
    kind: real_receptor
    period_ms: 40
    symbol: R_1
    meaning: the RGB camera above the belt
    outputs:
      image:
        type: image
        shape: [480, 640, 3]
        symbol: "{}^{C}I_{RGB}"
        meaning: "the camera image"
    params:
      width: 640
      height: 480
      fov_deg: 45
      # The camera's optical frame (x right, y down, z forward) in frame 0: 0.45 m above
      # the belt's upstream half, looking straight down.
      pose: {xyz: [-0.25, 0.40, 0.55], rpy_deg: [180, 0, 90]}

agents:
  a1:
    instance_of: picker

# Safety properties of the design, decided by `redcube check` (docs/properties.md).
properties:
  busy_only_while_placing:
    never: c1.STATUS == BUSY and c1 in Pick
    meaning: the gripper is never reported holding a cube while c1 is still picking one
  free_only_while_picking:
    never: c1 in Place and c1.STATUS == FREE
    meaning: c1 never carries on placing once the gripper is reported empty
