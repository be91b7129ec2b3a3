# Two arms, one belt: the reference design twice, upstream and downstream, coordinating.
#
# Agents a1 (upstream) and a2 (downstream) are each an instance of the template `picker` of
# agent_a1.yaml — the reference agent itself, not a copy — bound to its own arm and camera.
# The plant places the second arm, its container and its camera 0.9 m down a belt 2.05 m
# long (it starts where the one-arm cell's does), so that each arm stands to its part of
# the belt as the one-arm cell's arm does to the whole: each agent works in its own frame
# 0, its arm's base frame, and its memory and parameters (camera pose, container pose, the
# region it picks in) are those of agent_a1.yaml. The world frame W is the plant's, a1's
# frame 0; a2's frame 0 is W moved 0.9 m along the belt (+x).
#
# Coordination (an extension of the design, marked below), through one inter-agent buffer:
# in every step of its Pick, a1's c1 claims the cube it goes for, sending a2's c1 its track
# of it in W (position, time, the belt's velocity) and the time it sent it. a2's c1 yields
# a cube — gives up its Pick, and makes no move for it — that lies within 0.40 m along the
# belt of a1's claimed cube (carried forward at the belt's speed until the claim was sent,
# then left where a1 grasped or left it) while a1's last claim is at most 2 s old, or that
# is still upstream of 0.70 m along the belt in W (a1 works, and swings to its container,
# upstream of there), unless a2's fingers are already closing: so a2 never goes for the
# cube a1 goes for, keeps its arm clear of a1's, and takes every cube a1 lets pass. The
# patches give each agent's Pick its transitions again, with the claim added (a1) or the
# yielding added (a2); tests check that they are agent_a1.yaml's otherwise
# (tests/e2e/test_two_arms.py).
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
    belt: {pose: {xyz: [0.375, 0.40, 0.10]}, length: 2.05}
    arms:
      E1: {}
      E2: {base: {xyz: [0.9, 0.0, 0.0]}, container: {pose: {xyz: [1.25, -0.15, 0.0]}}}
    cameras: {R1: {}, R2: {}}

devices:
  E1:
    kind: real_effector
    period_ms: 1
    meaning: the upstream arm with its gripper; its base is the origin of W
    inputs: &arm_inputs
      m_dp: {type: vector, size: 6, unit: rad, meaning: desired increments of the motor shaft positions}
      w_e: {type: float, unit: m, meaning: gripper opening to command}
    outputs: &arm_outputs
      m_c: {type: vector, size: 6, unit: rad, meaning: current motor shaft positions}
      w_c: {type: float, unit: m, meaning: measured gripper opening}
    params: {gear_ratios: &gear_ratios [100, 100, 100, 100, 100, 100]}
  E2:
    kind: real_effector
    period_ms: 1
    meaning: the downstream arm with its gripper; its base 0.9 m down the belt
    inputs: *arm_inputs
    outputs: *arm_outputs
    params: {gear_ratios: *gear_ratios}
  R1:
    kind: real_receptor
    period_ms: 40
    meaning: the camera above the upstream arm's part of the belt
    outputs: &image
      image: {type: image, shape: [480, 640, 3], meaning: the camera image}
    params: {width: 640, height: 480, fov_deg: 45, pose: {xyz: [-0.25, 0.40, 0.55], rpy_deg: [180, 0, 90]}}
  R2:
    kind: real_receptor
    period_ms: 40
    meaning: the camera above the downstream arm's part of the belt (its pose in W)
    outputs: *image
    params: {width: 640, height: 480, fov_deg: 45, pose: {xyz: [0.65, 0.40, 0.55], rpy_deg: [180, 0, 90]}}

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
                               outlier_w_m: 0.002, stale_s: 0.3, lead_s: 0.01, max_speed: 0.2}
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
                      params: {max_turn_rad: 0.35, r_min: 0.30, z_min: 0.25}
                    - call: redcube.agents.a1.tracking:tracking_regulator
                      label: regulator R
                      extension: R for a moving target; 'arrived' stands for the seed's zero motion
                      in: {error: routed, v: v_next, X_0E: X_0E_hat, aligned: direct_next}
                      params: {period_s: 0.01, max_step_m: 0.01, max_step_rad: 0.03, tolerance_m: 0.002,
                               tolerance_rad: 0.035, gain: 0.6}
                    - call: redcube.agents.a1.grasp:grip
                      label: gripper
                      in: {w: w_next}
                  set: &command {T_E_dpc: motion, n_d: n_d, w_e: w_e}
                - target: memory
                  blocks:
                    - &pick_status
                      call: redcube.agents.a1.grasp:pick_status
                      label: status
                      in: {closing: closing_next, w_c: x_e.w_c, w: w_next, t_p: t_p_next, n: n_next}
                      params: {stall_m: 0.0003, empty_m: 0.002, lost_after_s: 1.0, x_max: 0.40}
                    - &remember
                      call: redcube.agents.a1.grasp:remember
                      label: command in flight
                  set: {STATUS: STATUS, w_p: w_e, give_up: give_up, closing: closing_after, releasing: {value: false},
                        track_p: p_next, track_v: v_next, track_t: t_p_next, track_w: w_next, track_yaw: yaw_next,
                        track_n: n_after,
                        w_c_prev: x_e.w_c, u_prev: u}
                - target: y_k
                  extension: *why
                  blocks:
                    - call: redcube.agents.a1.coordination:claim_in_world
                      label: the claim, in W
                      in: {p: p_next, v: v_next, t_p: t_p_next}
                      params: {T_W_0: identity}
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
                - target: y_e
                  when: not yielded
                  extension: *why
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
                               outlier_w_m: 0.002, stale_s: 0.3, lead_s: 0.01, max_speed: 0.2}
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
                      params: {max_turn_rad: 0.35, r_min: 0.30, z_min: 0.25}
                    - call: redcube.agents.a1.tracking:tracking_regulator
                      label: regulator R
                      extension: R for a moving target; 'arrived' stands for the seed's zero motion
                      in: {error: routed, v: v_next, X_0E: X_0E_hat, aligned: direct_next}
                      params: {period_s: 0.01, max_step_m: 0.01, max_step_rad: 0.03, tolerance_m: 0.002,
                               tolerance_rad: 0.035, gain: 0.6}
                    - call: redcube.agents.a1.grasp:grip
                      label: gripper
                      in: {w: w_next}
                    - call: redcube.agents.a1.coordination:yield_to_claim
                      label: leave a1's cube and part of the belt
                      extension: *why
                      in: {closing: closing_next, p_k: x_k.p, v_k: x_k.v, t_k: x_k.t_p, t_sent: x_k.t_sent}
                      params: {T_W_0: {xyz: [0.9, 0.0, 0.0], rpy: [0, 0, 0]}, belt_direction: [1, 0, 0],
                               clearance_m: 0.40, hold_s: 2.0, region_start_m: 0.70}
                  set: *command
                - target: memory
                  blocks:
                    - *pick_status
                    - call: redcube.agents.a1.coordination:give_up_yielded
                      label: give a yielded cube up
                      extension: *why
                      in: {give_up: give_up, closing: closing_after, n: n_after}
                    - *remember
                  set: {STATUS: STATUS, w_p: w_e, give_up: give_up_k, closing: closing_k, releasing: {value: false},
                        track_p: p_next, track_v: v_next, track_t: t_p_next, track_w: w_next, track_yaw: yaw_next,
                        track_n: n_k,
                        w_c_prev: x_e.w_c, u_prev: u}
