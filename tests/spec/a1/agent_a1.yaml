# The seed's design of agent a1 as it was first written, frozen for the derived-facts tests:
# the control blocks are the real ones, the effector's and receptor's are stubs beside it.
# The red-cube picker: the seed's embodied-agent design, executable.
#
# One agent a1: control subsystem c1 (10 ms), virtual effector e1_1 (1 ms) bound to the arm
# E1, virtual receptor r1_1 (40 ms) bound to the camera R1. Names follow the seed: T_A_B is
# the pose of frame B in frame A ({}^{A}T_{B}); frames 0 (global), C (camera), E (gripper),
# G (the cube), P (the container); _c current, _d desired.
#
# Everything the seed does not say is marked with an `extension:` key saying why it is there.
redcube: 1
name: red_cube_picker
description: >
  A 6-DOF arm with a continuously controlled two-finger gripper throws the red cubes that
  ride a conveyor into a container, seen by one RGB camera.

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

devices:
  E1:
    kind: real_effector
    period_ms: 1
    symbol: E_1
    meaning: the 6-DOF arm with its two-finger gripper, under joint position servos
    inputs:
      m_dp: {type: vector, size: 6, unit: rad, symbol: "m_{d'}", meaning: desired increments of the motor shaft positions}
      w_e: {type: float, unit: m, symbol: w_e, meaning: gripper opening to command}
    outputs:
      m_c: {type: vector, size: 6, unit: rad, symbol: m_c, meaning: current motor shaft positions}
      w_c:
        type: float
        unit: m
        symbol: w_c
        meaning: measured gripper opening
        extension: lets the agent tell a grasp that closed on nothing
    params:
      robot: {gear_ratios: [100, 100, 100, 100, 100, 100]}
  R1:
    kind: real_receptor
    period_ms: 40
    symbol: R_1
    meaning: the RGB camera above the belt
    outputs:
      image: {type: image, shape: [480, 640, 3], symbol: "{}^{C}I_{RGB}", meaning: the camera image}
    params:
      width: 640
      height: 480
      fov_deg: 45

agents:
  a1:
    meaning: the red-cube picking agent
    subsystems:
      c1:
        kind: control
        symbol: c_1
        period_ms: 10
        period_reason: >
          the arm is accurate and much faster than the belt; 10 effector steps per control
          step, so the tip's aim is corrected every 1 cm of travel
        meaning: decides the next step of the algorithm
        memory:
          T_0_P:
            type: pose
            symbol: "{}^{0}T_{P}"
            meaning: pose of the container in the global frame
            init: {xyz: [0.0, -0.55, 0.25], rpy: [0, 0, 0]}
          T_0_C:
            type: pose
            symbol: "{}^{0}T_{C}"
            meaning: pose of the camera in the global frame
            init: {xyz: [0.55, 0.0, 0.75], rpy_deg: [180, 0, -90]}
          T_EG_d:
            type: pose
            symbol: "{}^{E}_{G}T_d"
            meaning: desired pose of the object relative to the gripper (the grasp pose)
            init: identity
          T_EP_d:
            type: pose
            symbol: "{}^{E}_{P}T_d"
            meaning: desired pose of the container relative to the gripper (the release pose)
            init: {xyz: [0.0, 0.0, 0.25], rpy_deg: [180, 0, 0]}
          k: {type: float, unit: m, symbol: k, meaning: closing margin of the gripper, init: 0.004}
          w_max: {type: float, unit: m, symbol: "w_{max}", meaning: maximum gripper opening, init: 0.08}
          w_p: {type: float, unit: m, symbol: w_p, meaning: previous commanded gripper opening, init: 0.08}
          n_d:
            type: int
            symbol: n_d
            meaning: effector steps for one command (c1 time step / e1_1 time step)
            init: {period_ratio: [c1, e1_1]}
          STATUS:
            type: enum
            values: [FREE, BUSY]
            symbol: STATUS
            meaning: FREE (picking, or idle) or BUSY (carrying the picked object)
            init: FREE
        inputs:
          x_r:
            from: r1_1.y_c
            symbol: "{}^{c}x_{r}"
            meaning: the recognised red cube, from the virtual receptor
          x_e:
            from: e1_1.y_c
            symbol: "{}^{c}x_{e}"
            meaning: the gripper's pose, from the virtual effector
        outputs:
          y_e:
            to: e1_1.x_c
            symbol: "{}^{c}y_{e}"
            meaning: the command to the virtual effector
            fields:
              T_E_dpc: {type: pose, symbol: "{}^{E}T_{d',c}", meaning: "relative motion to make, in the current gripper frame"}
              n_d: {type: int, symbol: n_d, meaning: in how many effector steps to make it}
              w_e: {type: float, unit: m, symbol: w_e, meaning: gripper opening to command}
        behaviours:
          Idle:
            meaning: no cube to pick and nothing carried; hold still
            initial: not new(x_r) and STATUS == FREE
            terminal: true
            transitions:
              - target: y_e
                set:
                  T_E_dpc: {value: identity}
                  n_d: n_d
                  w_e: w_p
          Pick:
            meaning: approach the seen cube and close the gripper on it
            initial: new(x_r) and STATUS == FREE
            terminal: STATUS == BUSY
            transitions:
              - target: y_e
                blocks:
                  - call: redcube.agents.a1.control:object_in_gripper
                    label: object in the gripper frame
                    in: {X_0E: x_e.T_0E_c, X_0C: T_0_C, X_CG: x_r.T_CG_c}
                  - call: redcube.agents.a1.control:pose_error
                    label: error
                    in: {X_current: X_EG, X_desired: T_EG_d}
                  - call: redcube.agents.a1.control:regulator
                    label: regulator R
                    extension: the seed leaves R open; it limits the tip to 1 cm per step and returns the identity within a tolerance
                    params: {max_step_m: 0.01, max_step_rad: 0.03, tolerance_m: 0.001, tolerance_rad: 0.0175}
                  - call: redcube.agents.a1.control:grip_on_arrival
                    label: gripper
                    in: {w: x_r.w}
                set: {T_E_dpc: motion, n_d: n_d, w_e: w_e}
              - target: memory
                blocks:
                  - call: redcube.agents.a1.control:busy_on_arrival
                    label: status
                set: {STATUS: STATUS, w_p: w_e}
          Place:
            meaning: carry the cube over the container and drop it
            initial: STATUS == BUSY
            terminal: STATUS == FREE
            transitions:
              - target: y_e
                blocks:
                  - call: redcube.agents.a1.control:container_in_gripper
                    label: container in the gripper frame
                    in: {X_0E: x_e.T_0E_c, X_0P: T_0_P}
                  - call: redcube.agents.a1.control:pose_error
                    label: error
                    in: {X_current: X_EP, X_desired: T_EP_d}
                  - call: redcube.agents.a1.control:regulator
                    label: regulator R
                    params: {max_step_m: 0.01, max_step_rad: 0.03, tolerance_m: 0.001, tolerance_rad: 0.0175}
                  - call: redcube.agents.a1.control:release_on_arrival
                    label: gripper
                set: {T_E_dpc: motion, n_d: n_d, w_e: w_e}
              - target: memory
                blocks:
                  - call: redcube.agents.a1.control:free_on_arrival
                    label: status
                set: {STATUS: STATUS, w_p: w_e}

      e1_1:
        kind: virtual_effector
        symbol: e_{1,1}
        period_ms: 1
        period_reason: typical for robot controllers; at 1 m/s the tip moves at most 1 mm per step
        meaning: the interface to the arm; turns relative Cartesian motions into motor increments
        memory:
          theta_p:
            type: vector
            size: 6
            unit: rad
            symbol: \Theta_p
            meaning: previous joint positions (the seed of inverse kinematics)
            init: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
          w_p: {type: float, unit: m, symbol: w_p, meaning: previous gripper opening, init: 0.08}
        inputs:
          x_c:
            from: c1.y_e
            symbol: "{}^{e}x_{c}"
            meaning: the command from c1
          x_E:
            from: E1
            symbol: "{}^{e}x_{E}"
            meaning: the arm's motor positions
        outputs:
          y_c:
            to: c1.x_e
            symbol: "{}^{e}y_{c}"
            meaning: the gripper's pose, to c1
            fields:
              T_0E_c: {type: pose, symbol: "{}^{0}_{E}T_c", meaning: current absolute Cartesian pose of the gripper}
          y_E:
            to: E1
            symbol: "{}^{e}y_{E}"
            meaning: the command to the arm
        behaviours:
          Idle:
            meaning: no new command; hold the arm
            initial: not new(x_c)
            terminal: true
            transitions:
              - target: y_E
                blocks:
                  - call: a1_stubs:hold
                    label: no motion
                set: {m_dp: m_dp, w_e: w_p}
              - target: y_c
                blocks:
                  - call: a1_stubs:forward_kinematics
                    label: forward kinematics
                    in: {theta: theta_p}
                set: {T_0E_c: T_0E}
          Move:
            meaning: make the commanded motion in n_d steps
            initial: new(x_c)
            terminal: steps >= x_c.n_d
            transitions:
              - target: y_E
                blocks:
                  - call: a1_stubs:inverse_kinematics_step
                    label: share of the motion, inverse kinematics
                    in: {motion: x_c.T_E_dpc, n_d: x_c.n_d}
                  - call: a1_stubs:joints_to_motors
                    label: joint to motor conversion
                    params: {gear_ratios: [100, 100, 100, 100, 100, 100]}
                set: {m_dp: m_dp, w_e: x_c.w_e}
              - target: memory
                set: {theta_p: theta_d, w_p: x_c.w_e}
              - target: y_c
                when: steps >= x_c.n_d
                blocks:
                  - call: a1_stubs:motors_to_pose
                    label: motor to joint conversion, forward kinematics
                    in: {m: x_E.m_c}
                    params: {gear_ratios: [100, 100, 100, 100, 100, 100]}
                set: {T_0E_c: T_0E}

      r1_1:
        kind: virtual_receptor
        symbol: r_{1,1}
        period_ms: 40
        period_reason: >
          a typical camera gives 25 frames/s; at 0.1 m/s the cube moves at most 4 mm between
          frames, which is acceptable; a shorter step adds no information
        meaning: the interface to the camera; finds the red cube and measures it
        inputs:
          x_R:
            from: R1
            symbol: "{}^{r}x_{R}"
            meaning: the camera image
        outputs:
          y_c:
            to: c1.x_r
            symbol: "{}^{r}y_{c}"
            meaning: the recognised red cube, to c1
            fields:
              T_CG_c: {type: pose, symbol: "{}^{C}_{G}T_c", meaning: current pose of the red cube relative to the camera}
              w: {type: float, unit: m, symbol: w, meaning: the cube's width}
        behaviours:
          Measure:
            meaning: find the red cube in every image
            initial: true
            terminal: false
            transitions:
              - target: y_c
                when: found
                blocks:
                  - call: a1_stubs:measure_red_cube
                    label: red cube pose and width from the image
                    in: {image: x_R.image}
                set: {T_CG_c: T_CG, w: w}
