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
  A 6-DOF arm with a continuously controlled two-finger gripper picks the red cubes that
  ride a conveyor, seen by one RGB camera, carries each over a container and releases it
  there (the seed's "throws" them into the container).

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
      # The arm, stated once: the plant builds it from this description, and e1_1 reads it
      # ({device_param: robot}) for its kinematics, its gear ratios, its joints' count
      # (the vectors' sizes) and the arm's pose at start. An arm of a base pose other than
      # the world's has its own frame 0 (docs/plant.md).
      robot:
        urdf: arm.urdf
        joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint,
                 wrist_2_joint, wrist_3_joint]
        fingers: [finger_left_joint, finger_right_joint]
        tcp: tcp
        gear_ratios: [100, 100, 100, 100, 100, 100]
        home: [1.421, -1.8055, 1.806, -1.5713, -1.5708, -0.1498]
        base: identity
      # The arm's container, where c1 releases the cubes ({device_param: E1.container.pose}),
      # stated once: its pose is the centre of its inside bottom, in the arm's frame 0.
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
      # the belt's upstream half, looking straight down. Stated once: the plant places the
      # camera there, c1 ({device_param: R1.pose}) and r1_1 ({device_param: pose}) read it.
      pose: {xyz: [-0.25, 0.40, 0.55], rpy_deg: [180, 0, 90]}

agents:
  a1: &picker  # also the template `picker`, below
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
            meaning: pose of the container in the global frame (centre of its inside bottom)
            init: {device_param: E1.container.pose}
          T_0_C:
            type: pose
            symbol: "{}^{0}T_{C}"
            meaning: pose of the camera in the global frame
            init: {device_param: R1.pose}
          T_EG_d:
            type: pose
            symbol: "{}^{E}_{G}T_d"
            meaning: desired pose of the object relative to the gripper (the grasp pose; cube centre at the TCP, its z up)
            init: {xyz: [0, 0, 0], rpy_deg: [180, 0, 0]}
          T_EP_d:
            type: pose
            symbol: "{}^{E}_{P}T_d"
            meaning: "desired pose of the container relative to the gripper (the release pose: the cube's centre 0.25 m above its bottom)"
            init: {xyz: [0.0, 0.0, 0.25], rpy_deg: [180, 0, 0]}
          T_0_W:
            type: pose
            symbol: "{}^{0}T_{W}"
            meaning: "the gripper's waiting pose in the global frame (the arm's home: just downstream of the camera's view, 0.20 m above the belt)"
            init: {xyz: [-0.05, 0.40, 0.30], rpy_deg: [180, 0, 0]}
            extension: "a gripper left hovering over the belt after a Pick given up, or after a cube slipped out of it, hides the cubes from the camera"
          k:
            type: float
            unit: m
            symbol: "k"
            meaning: "closing margin of the gripper"
            init: 0.01
          w_max:
            type: float
            unit: m
            symbol: "w_{max}"
            meaning: "maximum gripper opening"
            init: 0.08
          w_p:
            type: float
            unit: m
            symbol: "w_p"
            meaning: "previous commanded gripper opening"
            init: 0.08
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
          u_prev:
            type: pose
            symbol: "{}^{E}T_{d',c}^{prev}"
            meaning: the previous command, still being made when the next is computed
            init: identity
            extension: the gripper pose c1 receives is one control step old; adding the command in flight predicts where it is now
          track_p:
            type: vector
            size: 3
            unit: m
            symbol: "\\hat p_G"
            meaning: the tracked cube's position in frame 0 at its last measurement
            init: [0, 0, 0]
            extension: the cube moves between camera frames and is hidden by the gripper near the grasp, so c1 tracks it
          track_v:
            type: vector
            size: 3
            unit: m/s
            symbol: "\\hat v_G"
            meaning: the belt velocity estimated from successive measurements (no encoder)
            init: [0, 0, 0]
            extension: feeds the belt's motion forward so the gripper tracks without lag
          track_t:
            type: float
            unit: s
            symbol: "\\hat t_G"
            meaning: "time of the last accepted measurement"
            init: -1.0
            extension: "ages the track"
          track_w:
            type: float
            unit: m
            symbol: "\\hat w"
            meaning: "the cube's width averaged over measurements"
            init: 0.0
            extension: "one noisy frame must not set the grip"
          track_yaw:
            type: float
            unit: rad
            symbol: "\\hat\\psi_G"
            meaning: "the cube's yaw about frame 0's z, from the last accepted measurement"
            init: 0.0
            extension: "a measurement of a cube partly hidden by the gripper must not turn the grasp"
          track_n:
            type: int
            symbol: "\\hat n"
            meaning: "measurements in the track (0 - no track)"
            init: 0
            extension: "starts a new track for each cube"
          closing:
            type: bool
            symbol: "c_{cl}"
            meaning: "the gripper is closing on the cube"
            init: false
            extension: "real fingers take time to close; the grasp latches"
          releasing:
            type: bool
            symbol: "c_{rl}"
            meaning: "the gripper is opening over the container"
            init: false
            extension: "real fingers take time to open; the release latches"
          give_up:
            type: bool
            symbol: "g"
            meaning: "Pick gives up this cube (lost, out of reach, or the grasp closed on nothing)"
            init: false
            extension: "the seed's Pick has no way out but a grasp"
          w_c_prev:
            type: float
            unit: m
            symbol: "w_c^{prev}"
            meaning: "the measured opening one step ago"
            init: 0.08
            extension: "a grasp holds when the closing fingers stall"
          T_0E_prev:
            type: pose
            symbol: "{}^{0}_{E}T_c^{prev}"
            meaning: "the gripper's reported pose one control step ago (kept in Place)"
            init: identity
            extension: "the release waits until the arm is still at the release pose"
          n_released:
            type: int
            symbol: "n_P"
            meaning: "cubes released into the container so far"
            init: 0
            extension: "each cube is released over the next spot of the container"
        inputs:
          x_r:
            from: r1_1.y_c
            symbol: "{}^{c}x_{r}"
            meaning: the recognised red cube, from the virtual receptor
          x_e:
            from: e1_1.y_c
            symbol: "{}^{c}x_{e}"
            meaning: the gripper's pose and opening, from the virtual effector
        outputs:
          y_e:
            to: e1_1.x_c
            symbol: "{}^{c}y_{e}"
            meaning: the command to the virtual effector
            fields:
              T_E_dpc:
                type: pose
                symbol: "{}^{E}T_{d',c}"
                meaning: "relative motion to make, in the current gripper frame"
              n_d:
                type: int
                symbol: "n_d"
                meaning: "in how many effector steps to make it"
              w_e:
                type: float
                unit: m
                symbol: "w_e"
                meaning: "gripper opening to command"
        behaviours:
          Idle:
            meaning: no cube to pick and nothing carried; hold still, or wait clear of the camera's view
            initial: not new(x_r) and STATUS == FREE
            terminal: true
            transitions:
              - target: y_e
                when: new(x_e)
                extension: >-
                  a gripper over the camera's view of the belt goes to the waiting pose, the
                  fingers open (a Pick given up may leave them closed on a cube's corner); before
                  the gripper's first pose (x_e not new) nothing is sent and e1_1 holds the arm
                blocks:
                  - call: redcube.agents.a1.grasp:predict_gripper
                    label: gripper pose now
                    in: {X_0E: x_e.T_0E_c}
                  - call: redcube.agents.a1.tracking:clear_the_view
                    label: clear the view
                    in: {X_0E: X_0E_hat, X_0W: T_0_W}
                    params: {view_min: [-0.45, 0.15], view_max: [-0.03, 0.65]}
                  - call: redcube.agents.a1.tracking:lift_first
                    label: rise first
                    extension: >-
                      a Pick given up low over a crowded belt left the gripper among the cubes;
                      it rises clear of them before it goes to the waiting pose
                    in: {X_0E: X_0E_hat}
                    params: {safe_z: 0.20, near_m: 0.05}
                  - call: redcube.agents.a1.control:regulator
                    label: regulator R
                    in: {error: target}
                    params: {max_step_m: 0.01, max_step_rad: 0.03, tolerance_m: 0.002, tolerance_rad: 0.035, gain: 0.7}
                set: {T_E_dpc: motion, n_d: n_d, w_e: w_max}
              - target: memory
                when: new(x_e)
                blocks:
                  - call: redcube.agents.a1.grasp:remember
                    label: command in flight
                set: {u_prev: u}
          Pick:
            meaning: approach the seen cube and close the gripper on it
            initial: new(x_r) and STATUS == FREE
            terminal: STATUS == BUSY or give_up
            transitions:
              - target: y_e
                blocks:
                  - call: redcube.agents.a1.grasp:predict_gripper
                    label: gripper pose now
                    extension: compensates the effector's one-step report delay
                    in: {X_0E: x_e.T_0E_c}
                  - call: redcube.agents.a1.tracking:track_cube
                    label: track the cube, predict it
                    extension: velocity estimate and prediction, see track_p
                    in: {X_0C: T_0_C, X_CG: x_r.T_CG_c, t_img: x_r.t_img, w: x_r.w, p: track_p, v: track_v,
                         t_p: track_t, w_f: track_w, yaw_f: track_yaw, n: track_n}
                    params: {belt_direction: [1, 0, 0], gain_v: 0.3, gate_m: 0.03, outlier_m: 0.0025,
                             outlier_w_m: 0.002, stale_s: 0.3, lead_s: 0.01, max_speed: 0.2,
                             restart_speed: 0.15, restart_w_m: 0.002, other_m: 0.08, other_stale_s: 0.8}
                  - call: redcube.agents.a1.control:object_in_gripper
                    label: object in the gripper frame
                    in: {X_0E: X_0E_hat, X_0C: T_0_C, X_CG: X_CG_hat}
                  - call: redcube.agents.a1.tracking:pose_error_mod90
                    label: error
                    extension: a cube can be grasped at four yaws; the nearest is taken
                    in: {X_current: X_EG, X_desired: T_EG_d}
                  - call: redcube.agents.a1.tracking:approach_from_above
                    label: approach from above
                    extension: the fingers come down only once over the cube, so they hit neither cube nor belt
                    in: {X_0E: X_0E_hat}
                    params: {hover_m: 0.10, slope: 2.0, yaw_slope_m_per_rad: 0.2}
                  - call: redcube.agents.a1.tracking:around_the_base
                    label: round the base
                    extension: long moves go round the base, away from the singular axis
                    in: {X_0E: X_0E_hat, direct: aligned}
                    params: {max_turn_rad: 0.35, r_min: 0.30, z_min: 0.25,
                             robot: {device_param: E1.robot}}
                  - call: redcube.agents.a1.tracking:settle_first
                    label: a settled track first
                    extension: >-
                      a cube that slipped out of the gripper is seen while it falls back onto
                      the belt; a gripper sent back for it then struck it off the belt, or hid
                      it and closed where it was not
                    in: {target: routed, aligned: direct_next, v: v_next, n: n_next, X_0E: X_0E_hat,
                         X_0W: T_0_W}
                    params: {settle_n: 4, view_min: [-0.45, 0.15], view_max: [-0.03, 0.65]}
                  - call: redcube.agents.a1.tracking:keep_clear_of_neighbours
                    label: clear of the cubes around
                    extension: >-
                      on a crowded belt the gripper, low over the cube, went sideways through
                      the cubes next to it: when the track started again on another cube, and
                      when it followed a prediction unseen for longer than a grasp takes; it now
                      rises first, and holds above a cube it has not seen for 0.4 s unless the
                      cube's track holds 10 measurements (one the arm hid, or that rode out of the
                      view, held above so, rode past)
                    in: {target: settled, aligned: settled_aligned, X_0E: X_0E_hat, t_p: t_p_next,
                         n: n_next}
                    params: {unseen_s: 0.4, n_min: 4, n_trusted: 10, hover_m: 0.10, clear_z: 0.20, near_m: 0.05}
                  - call: redcube.agents.a1.tracking:tracking_regulator
                    label: regulator R
                    extension: R for a moving target; 'arrived' stands for the seed's zero motion
                    in: {error: held, v: settled_v, X_0E: X_0E_hat, aligned: held_aligned}
                    params: {period_s: 0.01, max_step_m: 0.01, max_step_rad: 0.03, tolerance_m: 0.002,
                             tolerance_rad: 0.035, gain: 0.6, brake_mps2: 10.0}
                  - call: redcube.agents.a1.grasp:grip
                    label: gripper
                    in: {w: w_next}
                set: {T_E_dpc: motion, n_d: n_d, w_e: w_e}
              - target: memory
                blocks:
                  - call: redcube.agents.a1.grasp:pick_status
                    label: status
                    in: {closing: closing_next, w_c: x_e.w_c, w: w_next, t_p: t_p_next, n: n_next}
                    params: {stall_m: 0.0003, empty_m: 0.002, lost_after_s: 1.0, x_max: 0.40, stuck_after_s: 2.0}
                  - call: redcube.agents.a1.grasp:remember
                    label: command in flight
                set: {STATUS: STATUS, w_p: w_e, give_up: give_up, closing: closing_after, releasing: {value: false},
                      track_p: p_next, track_v: v_next, track_t: t_p_next, track_w: w_next, track_yaw: yaw_next,
                      track_n: n_after,
                      w_c_prev: x_e.w_c, u_prev: u}
          Place:
            meaning: carry the cube over the container and drop it
            initial: STATUS == BUSY
            terminal: STATUS == FREE
            transitions:
              - target: y_e
                blocks:
                  - call: redcube.agents.a1.grasp:predict_gripper
                    label: gripper pose now
                    in: {X_0E: x_e.T_0E_c}
                  - call: redcube.agents.a1.grasp:release_spot
                    label: where to release this cube
                    extension: >-
                      released over one point, the cubes stood on each other in a tower that rose
                      above the walls, and a cube at rest on it is not in the container; the spots
                      are a 4 × 4 grid 7 cm apart (a 60 mm cube between walls 0.30 m apart), so two
                      layers hold 32 cubes
                    in: {X_0P: T_0_P, n: n_released}
                    params: {spots: [[-0.105, -0.105], [0.035, -0.105], [-0.035, 0.035], [0.105, 0.035],
                                     [-0.035, -0.105], [0.105, -0.105], [-0.105, 0.035], [0.035, 0.035],
                                     [-0.105, -0.035], [0.035, -0.035], [-0.035, 0.105], [0.105, 0.105],
                                     [-0.035, -0.035], [0.105, -0.035], [-0.105, 0.105], [0.035, 0.105]]}
                  - call: redcube.agents.a1.control:container_in_gripper
                    label: container in the gripper frame
                    in: {X_0E: X_0E_hat, X_0P: X_0P_n}
                  - call: redcube.agents.a1.control:pose_error
                    label: error
                    in: {X_current: X_EP, X_desired: T_EP_d}
                  - call: redcube.agents.a1.grasp:carry_over
                    label: lift first, lower over the container
                    extension: >-
                      the cube is lifted clear of the belt before it travels sideways, and lowered
                      onto the release pose only over the container, on a way that changes
                      smoothly with the gripper's pose; a rise-first rule that switched on and off
                      as the gripper crossed a height made it bob over the container
                    in: {X_0E: X_0E_hat}
                    params: {safe_z: 0.30, low_z: 0.27, slope: 1.0, over_m: 0.05}
                  - call: redcube.agents.a1.tracking:around_the_base
                    label: round the base
                    extension: long moves go round the base, away from the singular axis
                    in: {X_0E: X_0E_hat}
                    params: {max_turn_rad: 0.35, r_min: 0.30, z_min: 0.25,
                             robot: {device_param: E1.robot}}
                  - call: redcube.agents.a1.control:regulator
                    label: regulator R
                    extension: >-
                      the seed leaves R open; it limits the tip to 1 cm per step, slows it to stop
                      at the target braking at 4 m/s² (the arm lags its command, and came down on
                      the release pose at full speed and overshot it by 6 cm), and returns the
                      identity within a tolerance
                    in: {error: routed}
                    params: {max_step_m: 0.01, max_step_rad: 0.03, tolerance_m: 0.002, tolerance_rad: 0.035, gain: 0.7,
                             brake_mps2: 4.0, period_s: 0.01, brake_radps2: 10.0}
                  - call: redcube.agents.a1.grasp:release
                    label: gripper
                    extension: >-
                      opens only once the arm itself (its reported pose, not the prediction) is
                      still at the release pose: opened as the predicted pose passed it, the
                      fingers let go of a cube the arm swung through at 1.3 m/s, and threw it
                    in: {X_0E: x_e.T_0E_c, X_0E_prev: T_0E_prev, X_0P: X_0P_n, X_EP_d: T_EP_d}
                    params: {tolerance_m: 0.005, tolerance_rad: 0.05, still_mps: 0.05, period_s: 0.01}
                set: {T_E_dpc: motion, n_d: n_d, w_e: w_e}
              - target: memory
                blocks:
                  - call: redcube.agents.a1.grasp:place_status
                    label: status
                    in: {releasing: releasing_next, w_c: x_e.w_c, n: n_released}
                    params: {open_m: 0.004, empty_m: 0.002}
                  - call: redcube.agents.a1.grasp:remember
                    label: command in flight
                set: {STATUS: STATUS, w_p: w_e, releasing: releasing_next, u_prev: u, w_c_prev: x_e.w_c,
                      track_n: {value: 0}, closing: {value: false}, T_0E_prev: x_e.T_0E_c,
                      n_released: n_next}

      e1_1:
        kind: virtual_effector
        symbol: e_{1,1}
        period_ms: 1
        period_reason: typical for robot controllers; at 1 m/s the tip moves at most 1 mm per step
        meaning: the interface to the arm; turns relative Cartesian motions into motor increments
        memory:
          theta_p:
            type: vector
            size: {device_param: robot.joints}
            unit: rad
            symbol: \Theta_p
            meaning: previous joint positions (the seed of inverse kinematics); the arm's home pose at start
            init: {device_param: robot.home}
          w_p:
            type: float
            unit: m
            symbol: "w_p"
            meaning: "previous gripper opening"
            init: 0.08
        inputs:
          x_c:
            from: c1.y_e
            symbol: "{}^{e}x_{c}"
            meaning: the command from c1
          x_E:
            from: E1
            symbol: "{}^{e}x_{E}"
            meaning: the arm's motor positions and gripper opening
        outputs:
          y_c:
            to: c1.x_e
            symbol: "{}^{e}y_{c}"
            meaning: the gripper's pose and opening, to c1
            fields:
              T_0E_c:
                type: pose
                symbol: "{}^{0}_{E}T_c"
                meaning: "current absolute Cartesian pose of the gripper"
              w_c:
                type: float
                unit: m
                symbol: "w_c"
                meaning: "measured gripper opening"
                extension: "tells c1 when a grasp holds or closed on nothing"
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
                  - call: redcube.agents.a1.effector:hold
                    label: no motion
                    params: {robot: {device_param: robot}}
                set: {m_dp: m_dp, w_e: w_p}
              - target: y_c
                blocks:
                  - call: redcube.agents.a1.effector:forward_kinematics
                    label: forward kinematics
                    in: {theta: theta_p}
                    params: {robot: {device_param: robot}}
                set: {T_0E_c: T_0E, w_c: x_E.w_c}
          Move:
            meaning: make the commanded motion in n_d steps
            initial: new(x_c)
            terminal: steps >= x_c.n_d
            transitions:
              - target: y_E
                blocks:
                  - call: redcube.agents.a1.effector:bounded_lag
                    label: start within reach of the arm
                    extension: >-
                      c1 plans from the measured pose; while the arm is held back, its motions
                      would pile up in the commanded joint positions, which ran 0.3 m from the
                      arm and wound its shoulder to the joint limit
                    in: {m: x_E.m_c}
                    params: {robot: {device_param: robot}, max_lag_rad: 0.15}
                  - call: redcube.agents.a1.effector:inverse_kinematics_step
                    label: share of the motion, inverse kinematics
                    in: {motion: x_c.T_E_dpc, n_d: x_c.n_d, theta_p: theta_s}
                    params: {robot: {device_param: robot}, iterations: 2, one_step_error: 0.005,
                             damping: 1.0e-9, posture_rate: 0.0005}
                  - call: redcube.agents.a1.effector:within_speed_limits
                    label: within the joints' speed limits
                    extension: >-
                      a joint commanded faster than it can turn falls behind, more than the one
                      control step c1 predicts: a Panda (2.175 rad/s) swung about its target
                    params: {robot: {device_param: robot}, period_s: 0.001, speed_share: 0.8}
                  - call: redcube.agents.a1.effector:joints_to_motors
                    label: joint to motor conversion
                    in: {theta_d: theta_l}
                    params: {robot: {device_param: robot}}
                set: {m_dp: m_dp, w_e: x_c.w_e}
              - target: memory
                set: {theta_p: theta_l, w_p: x_c.w_e}
              - target: y_c
                when: steps >= x_c.n_d
                blocks:
                  - call: redcube.agents.a1.effector:motors_to_pose
                    label: motor to joint conversion, forward kinematics
                    in: {m: x_E.m_c}
                    params: {robot: {device_param: robot}}
                set: {T_0E_c: T_0E, w_c: x_E.w_c}

      r1_1:
        kind: virtual_receptor
        symbol: r_{1,1}
        period_ms: 40
        period_reason: >
          a typical camera gives 25 frames/s; at 0.1 m/s the cube moves at most 4 mm between
          frames, which is acceptable; a shorter step adds no information
        meaning: the interface to the camera; finds the red cube and measures it
        memory:
          frame_crc:
            type: int
            symbol: "c_{I}"
            meaning: "the CRC-32 of the last image (-1: none yet)"
            init: -1
            extension: >-
              a stalled camera sends its last image again; measured again, it would put the
              cube where it was at a newer time, and c1 would take the cube to have stopped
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
              T_CG_c:
                type: pose
                symbol: "{}^{C}_{G}T_c"
                meaning: "current pose of the red cube relative to the camera"
              w:
                type: float
                unit: m
                symbol: "w"
                meaning: "the cube's width"
              t_img:
                type: float
                unit: s
                symbol: "t_{img}"
                meaning: "when the image was taken"
                extension: "lets c1 age the measurement and estimate the belt speed"
        behaviours:
          Wait:
            meaning: no new image (none yet, or the frame was lost); nothing to measure
            initial: not new(x_R)
            terminal: true
            extension: >-
              the seed's Measure runs in every step on whatever image is in x_R; a camera
              that loses frames leaves x_R empty at the start (reading it stops the run) or
              holding the last image, which would be measured again and sent with a newer
              time stamp
          Measure:
            meaning: find the red cube in the new image
            initial: new(x_R)
            terminal: true
            extension: >-
              one step per image (the seed's has initial true and terminal false); R1 and r1_1
              share their period, so the image arrives in the tick of the step and t is the
              time it was taken
            transitions:
              - target: memory
                extension: an image that is the last one again, byte for byte, is not measured
                blocks:
                  - call: redcube.agents.a1.receptor:same_image
                    label: the same image again?
                    in: {image: x_R.image, previous: frame_crc}
                set: {frame_crc: digest}
              - target: y_c
                when: fresh and found
                blocks:
                  - call: redcube.agents.a1.receptor:measure_red_cube
                    label: red cube pose and width from the image
                    extension: >-
                      a red cube whose centre lies farther than belt_half_width from the belt's
                      centre line (through belt_centre along belt_direction) is past the belt's
                      edge and not reported: it rides no belt, and reaching for it took the arm
                      to the end of its reach, where its shoulder wound to the joint limit
                    in: {image: x_R.image}
                    params:
                      width: {device_param: width}
                      height: {device_param: height}
                      fov_deg: {device_param: fov_deg}
                      principal_offset_px: [0.5, -0.5]
                      T_0_C: {device_param: pose}
                      belt_height: 0.10
                      belt_direction: [1, 0, 0]
                      belt_centre: [-0.10, 0.40]
                      belt_half_width: 0.12
                set: {T_CG_c: T_CG, w: w, t_img: t}

# Safety properties of the design, decided by `redcube check` (docs/properties.md).
properties:
  busy_only_while_placing:
    never: c1.STATUS == BUSY and c1 in Pick
    meaning: the gripper is never reported holding a cube while c1 is still picking one
  free_only_while_picking:
    never: c1 in Place and c1.STATUS == FREE
    meaning: c1 never carries on placing once the gripper is reported empty

# The design above as a template, for a system that runs it more than once
# (specs/two_arms.yaml): the agent a1 exactly (a YAML alias of it), without parameters. An
# instance binds its own devices, and adds what it needs, with a patch.
templates:
  picker:
    meaning: the red-cube picking agent a1 (its control subsystem, virtual effector and receptor)
    agent: *picker
