"""The real effector E1: the arm and its two-finger gripper in PyBullet, as its robot
description says (URDF, arm joints in motor order, the two finger joints, TCP frame).

Interface (the only channel to the agent): it takes desired motor-shaft position
increments `m_dp` (motor rad; motor = joint angle × gear ratio) and a gripper opening
`w_e` (m), and gives the current motor positions `m_c` and the measured opening `w_c`.

Increments are integrated into a joint command (clamped to the joint limits); a
reference follows the command no faster than each joint's speed limit, and PyBullet's
position servo tracks the reference with the joint's rated effort. The fingers work the
same way (their reference moves at the finger speed) and are coupled by a JOINT_GEAR
constraint, because PyBullet ignores <mimic> and two uncoupled position-controlled
fingers leave a grasped cube off centre. The largest opening is the sum of the two finger
joints' upper limits.
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as p

from redcube.plant.config import ArmConfig


def joint_map(client: int, body: int) -> dict[str, int]:
    """PyBullet joint indices by URDF joint name (PyBullet also counts fixed joints)."""
    out = {}
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        out[p.getJointInfo(body, j, physicsClientId=client)[1].decode()] = j
    return out


def link_index(client: int, body: int, link_name: str) -> int:
    """PyBullet link index of a URDF link (a link's index is that of its parent joint)."""
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        if p.getJointInfo(body, j, physicsClientId=client)[12].decode() == link_name:
            return j
    raise KeyError(f"no link named {link_name!r}")


class Arm:
    """The arm in one physics client: loading, servoing, reading."""

    def __init__(self, client: int, cfg: ArmConfig, dt: float) -> None:
        self.client = client
        self.cfg = cfg
        self.dt = dt
        self.body = p.loadURDF(
            cfg.urdf_path,
            basePosition=cfg.base.xyz,
            baseOrientation=p.getQuaternionFromEuler(cfg.base.rpy),
            useFixedBase=True,
            flags=p.URDF_USE_INERTIA_FROM_FILE if cfg.inertia == "urdf" else 0,
            physicsClientId=client,
        )
        names = joint_map(client, self.body)
        self.joints = [names[n] for n in cfg.joint_names]
        self.fingers = [names[n] for n in cfg.finger_joint_names]
        self.tcp_link = link_index(client, self.body, cfg.tcp_frame)
        offset = cfg.tcp_offset
        self.tcp_offset = (
            None
            if offset == type(offset)()
            else (np.array(offset.xyz, dtype=float), offset.rotation())
        )
        info = [p.getJointInfo(self.body, j, physicsClientId=client) for j in self.joints]
        self.lower = np.array([i[8] for i in info])
        self.upper = np.array([i[9] for i in info])
        self.effort = np.array([i[10] for i in info])
        self.max_speed = np.array([i[11] for i in info])
        self.nq = len(self.joints)
        self.max_opening = float(
            sum(p.getJointInfo(self.body, j, physicsClientId=client)[9] for j in self.fingers)
        )
        self.gear = np.array(cfg.gear_ratios, dtype=float)
        self.q_cmd = np.clip(np.array(cfg.home_q, dtype=float), self.lower, self.upper)
        self.q_ref = self.q_cmd.copy()
        self.w_cmd = self.max_opening
        self.w_ref = self.max_opening
        self._pending = np.zeros(self.nq)
        self._max_step = self.max_speed * dt
        self._servoed = [*self.joints, *self.fingers]
        self._forces = (*self.effort.tolist(), cfg.finger_force_n, cfg.finger_force_n)
        self._kp = (cfg.position_gain,) * (self.nq + 2)
        self._kd = (cfg.velocity_gain,) * (self.nq + 2)
        self._sent: tuple[float, ...] = ()
        self._sent_velocities: tuple[float, ...] = ()
        self._queued = False  # increments wait in _pending
        self._settled = False  # q_ref has reached q_cmd and the last targets were sent
        self._reset_state()
        self._set_speed_limits()
        self._couple_fingers()
        for j in self.fingers:
            p.changeDynamics(
                self.body, j, lateralFriction=cfg.finger_friction, physicsClientId=client
            )

    def _reset_state(self) -> None:
        for j, q in zip(self.joints, self.q_ref, strict=True):
            p.resetJointState(self.body, j, float(q), physicsClientId=self.client)
        for j in self.fingers:
            p.resetJointState(self.body, j, self.w_ref / 2, physicsClientId=self.client)

    def _couple_fingers(self) -> None:
        """Mirror the fingers: both joint axes point outwards, so the gear ratio is -1."""
        left, right = self.fingers
        self.gear_constraint = p.createConstraint(
            self.body,
            left,
            self.body,
            right,
            p.JOINT_GEAR,
            (1, 0, 0),
            (0, 0, 0),
            (0, 0, 0),
            physicsClientId=self.client,
        )
        p.changeConstraint(
            self.gear_constraint,
            gearRatio=-1,
            erp=self.cfg.gear_erp,
            maxForce=self.cfg.gear_max_force_n,
            physicsClientId=self.client,
        )

    def command(self, m_dp: np.ndarray, w_e: float) -> None:
        """Queue motor increments (summed until the next step) and the latest opening."""
        m_dp = np.asarray(m_dp, dtype=float).reshape(self.nq)
        if not math.isfinite(w_e) or not np.isfinite(m_dp).all():
            raise ValueError("effector command must be finite")
        if m_dp.any():
            self._pending += m_dp
            self._queued = True
        self.w_cmd = float(min(max(w_e, 0.0), self.max_opening))

    def actuate(self) -> None:
        """Apply the queued command and set the servo targets for the coming step: one call
        for all the joints, and none when the targets are those already set (at rest)."""
        if not self._queued and self._settled and self.w_ref == self.w_cmd:
            return  # PyBullet's motors keep their targets from step to step
        if self._queued:
            self.q_cmd = np.clip(self.q_cmd + self._pending / self.gear, self.lower, self.upper)
            self._pending[:] = 0.0
            self._queued = False
        step = np.clip(self.q_cmd - self.q_ref, -self._max_step, self._max_step)
        self.q_ref = self.q_ref + step
        self._settled = bool(np.array_equal(self.q_ref, self.q_cmd)) and not step.any()
        w_step = 2 * self.cfg.finger_speed_mps * self.dt
        self.w_ref += min(max(self.w_cmd - self.w_ref, -w_step), w_step)
        targets = (*self.q_ref.tolist(), self.w_ref / 2, self.w_ref / 2)
        velocities = (*(step / self.dt).tolist(), 0.0, 0.0)
        if targets == self._sent and velocities == self._sent_velocities:
            return
        p.setJointMotorControlArray(
            self.body,
            self._servoed,
            p.POSITION_CONTROL,
            targetPositions=targets,
            targetVelocities=velocities,
            forces=self._forces,
            positionGains=self._kp,
            velocityGains=self._kd,
            physicsClientId=self.client,
        )
        self._sent, self._sent_velocities = targets, velocities

    def _set_speed_limits(self) -> None:
        """Give each arm joint's motor its speed limit, once: PyBullet keeps a motor's
        velocity clamp (`maxVelocity`) until it is set again, and the array call that
        servoes every step cannot set it."""
        for joint, q, effort, limit in zip(
            self.joints, self.q_ref, self.effort, self.max_speed, strict=True
        ):
            p.setJointMotorControl2(
                self.body,
                joint,
                p.POSITION_CONTROL,
                targetPosition=float(q),
                targetVelocity=0.0,
                force=float(effort),
                positionGain=self.cfg.position_gain,
                velocityGain=self.cfg.velocity_gain,
                maxVelocity=float(limit),
                physicsClientId=self.client,
            )

    def joint_positions(self) -> np.ndarray:
        """Measured joint angles (rad), in the configured joint order."""
        states = p.getJointStates(self.body, self.joints, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def opening(self) -> float:
        """Measured gripper opening (m): the sum of the two finger joint values."""
        states = p.getJointStates(self.body, self.fingers, physicsClientId=self.client)
        return float(states[0][0] + states[1][0])

    def read(self) -> dict[str, np.ndarray | float]:
        """The real effector's output: motor positions m_c and opening w_c (one query)."""
        states = p.getJointStates(self.body, self._servoed, physicsClientId=self.client)
        n = self.nq
        m_c = np.array([s[0] for s in states[:n]]) * self.gear
        return {"m_c": m_c, "w_c": float(states[n][0] + states[n + 1][0])}

    def tcp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Ground-truth TCP position and 3x3 rotation in world frame 0."""
        state = p.getLinkState(
            self.body, self.tcp_link, computeForwardKinematics=1, physicsClientId=self.client
        )
        rot = np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        if self.tcp_offset is not None:
            xyz, offset = self.tcp_offset
            return np.array(state[4]) + rot @ xyz, rot @ offset
        return np.array(state[4]), rot
