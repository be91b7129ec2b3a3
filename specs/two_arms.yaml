# Two arms, one belt: the reference design twice, upstream and downstream, coordinating.
#
# Agents a1 (upstream) and a2 (downstream) are each an instance of the template `picker` of
# agent_a1.yaml — the reference agent itself, not a copy — bound to its own arm and camera.
# The plant places the second arm, its container and its camera 1.2 m down a belt 2.35 m
# long (it starts where the one-arm cell's does and ends 0.50 m past E2; that one ends
# 0.45 m past its arm), so that each arm stands to its part of the belt as the one-arm
# cell's arm does to the whole: each agent works in its own frame 0, its arm's base frame,
# and its memory and parameters (the region it picks in) are those of agent_a1.yaml; the
# camera's and the container's poses its c1 and r1_1 read are its own devices' parameters,
# given in its frame 0 (the same for both arms, written once), which the plant puts in W
# through the arm's base. The world frame W is the plant's, a1's frame 0; a2's frame 0 is W
# moved 1.2 m along the belt (+x). a2's part of the belt (from its camera's view, 0.75 m in
# W, on) lies 0.35 m past the farthest a1 follows a cube (0.40 m) and past a1's container,
# so the arms cannot meet and a2 has the whole of its camera's view (with E2 at 0.9 m, a2
# had to leave the belt upstream of 0.70 m to a1 and could start on a cube only while it
# crossed 0.70-0.87 m; docs/reference-agent.md, "Two arms, one belt").
#
# Coordination (an extension of the design, marked below), through one inter-agent buffer:
# in every step of its Pick, a1's c1 claims the cube it goes for, sending a2's c1 its track
# of it in W (position, time, the belt's velocity) and the time it sent it. a2's c1 yields
# a cube — gives up its Pick, and makes no move for it — that lies within 0.40 m along the
# belt of a1's claimed cube (carried forward at the belt's speed until the claim was sent,
# then left where a1 grasped or left it) while a1's last claim is at most 2 s old, unless
# a2's fingers are already closing: so a2 never goes for the cube a1 goes for, and takes
# every cube a1 lets pass. The patches only add to agent_a1.yaml's Pick, item by item: a1's
# gets the claim as a third transition; a2's motion transition gets the yielding block and
# its `when`, its memory transition the give-up block (tests/e2e/test_two_arms.py checks
# that the rest is the reference's, and that the layout keeps each arm's camera and
# container where the reference's are).
redcube: 1
name: two_arms
description: >
  Two 6-DOF arms along one conveyor, each with its own camera and container, each running
  the reference red-cube picker; the upstream one claims the cube it goes for, the
  downstream one leaves that cube (and the belt near it) alone and takes what passes.

templates:
  picker: {file: agent_a1.yaml}

assumptions:
  belt_speed_max:
    value: 0.1
    unit: m/s
    meaning: the belt's highest speed (not controlled by the system)
    travel_per_step: [a1.r1_1, a2.r1_1]
  tip_speed_max:
    value: 1.0
    unit: m/s
    meaning: the highest speed of each manipulator's tip
    travel_per_step: [a1.e1_1, a1.c1, a2.e1_1, a2.c1]

plant:
  model: conveyor_cell
  scenario: scenarios/dense.yaml
  params:
    belt: {pose: {xyz: [0.525, 0.40, 0.10]}, length: 2.35}
    arms: {E1: {}, E2: {}}
    cameras: {R1: {}, R2: {}}

devices:
  E1:
    kind: real_effector
    period_ms: 1
    meaning: the upstream arm with its gripper; its base is the origin of W
    inputs: &arm_inputs
      m_dp: {type: vector, size: {device_param: robot.joints}, unit: rad,
             meaning: desired increments of the motor shaft positions}
      w_e: {type: float, unit: m, meaning: gripper opening to command}
    outputs: &arm_outputs
      m_c: {type: vector, size: {device_param: robot.joints}, unit: rad,
            meaning: current motor shaft positions}
      w_c: {type: float, unit: m, meaning: measured gripper opening}
    params:
      # agent_a1.yaml's arm and container; each arm's base is its pose in the world (W),
      # where its agent's claims are put ({device_param: E1.base}), and its container's
      # pose is in its own frame 0 (its base frame), where its agent's c1 reads it
      # ({device_param: E1.container.pose})
      base: identity
      container: &container
        pose: {xyz: [0.35, -0.15, 0.0], rpy: [0, 0, 0]}
      robot: &robot
        urdf: arm.urdf
        joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint,
                 wrist_2_joint, wrist_3_joint]
        fingers: [finger_left_joint, finger_right_joint]
        tcp: tcp
        gear_ratios: [100, 100, 100, 100, 100, 100]
        home: [1.421, -1.8055, 1.806, -1.5713, -1.5708, -0.1498]
  E2:
    kind: real_effector
    period_ms: 1
    meaning: the downstream arm with its gripper; its base 1.2 m down the belt
    inputs: *arm_inputs
    outputs: *arm_outputs
    params: {robot: *robot, container: *container, base: {xyz: [1.2, 0.0, 0.0]}}
  R1:
    kind: real_receptor
    period_ms: 40
    meaning: the camera above the upstream arm's part of the belt
    outputs: &image
      image: {type: image, shape: [480, 640, 3], meaning: the camera image}
    # each camera's pose in its arm's frame 0 (`frame`; R1's, E1's, is the world's), where
    # its agent's c1 and r1_1 read it ({device_param: R1.pose})
    params: {width: 640, height: 480, fov_deg: 45,
             pose: &camera_pose {xyz: [-0.25, 0.40, 0.55], rpy_deg: [180, 0, 90]}}
  R2:
    kind: real_receptor
    period_ms: 40
    meaning: the camera above the downstream arm's part of the belt
    outputs: *image
    params: {width: 640, height: 480, fov_deg: 45, pose: *camera_pose, frame: E2}

agents:
  a1:
    instance_of: picker
    meaning: the upstream picker; claims the cube it goes for
    patch:
      subsystems:
        c1:
          outputs:
            y_k:
              to: a2.c1.x_k
              symbol: "{}^{c}y_{k}"
              meaning: the cube a1 goes for, to a2
              extension: &why >-
                the coordination protocol: two arms on one belt must not both go for one cube,
                nor reach for cubes next to each other, and the seed's single agent has no one
                to tell which cube it goes for
              fields: &claim
                p: {type: vector, size: 3, unit: m, meaning: the claimed cube's position in W at t_p}
                v: {type: vector, size: 3, unit: m/s, meaning: the belt's velocity in W}
                t_p: {type: float, unit: s, meaning: when the claimed cube was at p}
                t_sent: {type: float, unit: s, meaning: when the claim was sent}
          behaviours:
            Pick:
              transitions:
                append:
                  - target: y_k
                    extension: *why
                    blocks:
                      - call: redcube.agents.a1.coordination:claim_in_world
                        label: the claim, in W
                        in: {p: p_next, v: v_next, t_p: t_p_next}
                        params: {T_W_0: {device_param: E1.base}}
                    set: {p: p_W, v: v_W, t_p: t_W, t_sent: t_sent}
  a2:
    instance_of: picker
    meaning: the downstream picker; leaves a1's claimed cube alone and takes what passes
    patch:
      subsystems:
        e1_1:
          inputs: {x_E: {from: E2}}
          outputs: {y_E: {to: E2}}
        r1_1:
          inputs: {x_R: {from: R2}}
        c1:
          inputs:
            x_k:
              from: a1.c1.y_k
              symbol: "{}^{c}x_{k}"
              meaning: the cube a1 goes for
              extension: *why
          behaviours:
            Pick:
              transitions:
                0:
                  when: not yielded
                  extension: *why
                  blocks:
                    append:
                      - call: redcube.agents.a1.coordination:yield_to_claim
                        label: leave a1's cube alone
                        extension: *why
                        in: {closing: closing_next, p_k: x_k.p, v_k: x_k.v, t_k: x_k.t_p, t_sent: x_k.t_sent}
                        params: {T_W_0: {device_param: E2.base}, belt_direction: [1, 0, 0],
                                 clearance_m: 0.40, hold_s: 2.0}
                1:
                  blocks:
                    append:
                      - call: redcube.agents.a1.coordination:give_up_yielded
                        label: give a yielded cube up
                        extension: *why
                        in: {give_up: give_up, closing: closing_after, n: n_after}
                  set: {give_up: give_up_k, closing: closing_k, track_n: n_k}
