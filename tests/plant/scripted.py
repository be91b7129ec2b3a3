"""A scripted picker for plant tests: ground-truth poses, damped-least-squares IK.

Not an agent: it reads the cube's true pose from the cell and drives the real effector
through its device interface only (motor increments and opening), moving the TCP at up to
1 m/s with a bounded acceleration, so the tests exercise the plant as an agent would.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from redcube.agents.a1.kinematics import ArmModel
from redcube.plant import ConveyorCell

DT = 0.001
DOWN = np.diag([1.0, -1.0, -1.0])
"""TCP orientation with z pointing down and x along world +x."""


def yaw_rotation(yaw: float) -> np.ndarray:
    """TCP pointing down, turned by yaw about the world z axis."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ DOWN


@dataclass
class Servo:
    """Cartesian TCP servo: one DLS IK step per millisecond from the commanded joints."""

    cell: ConveyorCell
    max_speed: float = 1.0
    max_accel: float = 4.0
    max_rot_speed: float = 3.0
    device: str | None = None
    """The arm it drives (default: the cell's first)."""

    def __post_init__(self) -> None:
        self.arm = ArmModel.from_config(self.cell.config, self.device)
        arm = self.cell.arm if self.device is None else self.cell.arms[self.device]
        self.gear = np.array(arm.cfg.gear_ratios)
        self.q = self.cell.read_effector(self.device)["m_c"] / self.gear
        self.speed = 0.0
        self.opening = self.cell.read_effector(self.device)["w_c"]

    def tcp(self) -> pin.SE3:
        """The TCP pose the commanded joints give (what the servo believes)."""
        return self.arm.tcp(self.q)

    def step_toward(self, position: np.ndarray, rotation: np.ndarray, feed: np.ndarray) -> float:
        """Command one step toward a pose moving at `feed` (m/s); return the distance left."""
        current = self.tcp()
        delta = np.asarray(position) - current.translation
        dist = float(np.linalg.norm(delta))
        allowed = min(self.max_speed, math.sqrt(2 * self.max_accel * dist))
        self.speed = min(allowed, self.speed + self.max_accel * DT)
        if dist > 1e-9:
            move = delta / dist * min(dist, self.speed * DT)
        else:
            move = np.zeros(3)
        move = move + np.asarray(feed) * DT
        rot_err = pin.log3(current.rotation.T @ rotation)
        angle = float(np.linalg.norm(rot_err))
        limit = self.max_rot_speed * DT
        if angle > limit:
            rot_err = rot_err * (limit / angle)
        twist = np.concatenate([current.rotation.T @ move, rot_err])
        jac = self.arm.tcp_jacobian(self.q)
        dq = np.linalg.solve(jac.T @ jac + 1e-6 * np.eye(jac.shape[1]), jac.T @ twist)
        self.q = self.q + dq
        self.cell.apply_effector(dq * self.gear, self.opening, self.device)
        self.cell.step()
        return dist

    def hold(self, steps: int, feed: np.ndarray | None = None) -> None:
        """Keep the TCP where it is (or moving with `feed`) for some steps."""
        for _ in range(steps):
            target = self.tcp()
            feed_now = np.zeros(3) if feed is None else feed
            self.step_toward(target.translation, target.rotation, feed_now)


def pick_and_place(
    cell: ConveyorCell,
    cube_id: int,
    log: Callable[[str], None] = print,
    device: str | None = None,
) -> dict:
    """Pick a cube from the moving belt and drop it into the container (of the arm named,
    which stands where the default arm does); return figures."""
    servo = Servo(cell, device=device)
    figures: dict[str, float] = {}
    while len(cell.cubes) <= cube_id:
        servo.hold(1)
    size = cell.cubes[cube_id].size_m
    while cell.cube_pose(cube_id)[0][0] < -0.40:
        servo.hold(1)
    belt_v = cell.belt.direction * cell.belt_speed
    rot = yaw_rotation(_grip_yaw(cell.cube_pose(cube_id)[1]))
    approach(servo, cube_id, np.zeros(3), rot)
    servo.opening = size - 0.01
    for _ in range(400):
        servo.step_toward(cell.cube_pose(cube_id)[0], rot, belt_v)
    figures["squeeze_opening_m"] = cell.read_effector(device)["w_c"]
    lift = servo.tcp().translation + np.array([0.0, 0.0, 0.15])
    _go(servo, lift, rot)
    before = _in_tcp(cell, cube_id, device)
    box = cell.config.arm_layout()[device or next(iter(cell.arms))][1]
    above_bin = np.array(box.pose.xyz) + np.array([0.0, 0.0, 0.30])
    start = cell.tick
    # Via a waypoint: the straight line to the bin passes too near the base axis.
    peak = _go(servo, np.array([0.30, 0.30, 0.30]), yaw_rotation(0.0))
    figures["peak_speed"] = max(peak, _go(servo, above_bin, yaw_rotation(0.0)))
    figures["transport_s"] = (cell.tick - start) * DT
    figures["held_opening_m"] = cell.read_effector(device)["w_c"]
    figures["slip_m"] = float(np.linalg.norm(_in_tcp(cell, cube_id, device) - before))
    servo.opening = 0.085
    servo.hold(300)
    while cell.cubes[cube_id].outcome != "binned" and cell.tick < start + 5000:
        servo.hold(1)
    return figures


def approach(servo: Servo, cube_id: int, offset: np.ndarray, rot: np.ndarray) -> None:
    """Come down on a moving cube: first 10 cm above it, then to its centre (+ offset)."""
    cell = servo.cell
    belt_v = cell.belt.direction * cell.belt_speed
    for height, tol in ((0.10, 0.003), (0.0, 0.0003)):
        for _ in range(3000):
            pos = cell.cube_pose(cube_id)[0] + offset + np.array([0.0, 0.0, height])
            if servo.step_toward(pos, rot, belt_v) < tol:
                break


def _go(servo: Servo, target: np.ndarray, rot: np.ndarray) -> float:
    """Move to a fixed pose; return the highest TCP speed measured on the way."""
    peak = 0.0
    last = servo.cell.tcp_pose(servo.device)[0]
    for _ in range(5000):
        left = servo.step_toward(target, rot, np.zeros(3))
        now = servo.cell.tcp_pose(servo.device)[0]
        peak = max(peak, float(np.linalg.norm(now - last)) / DT)
        last = now
        if left < 0.001:
            break
    return peak


def _in_tcp(cell: ConveyorCell, cube_id: int, device: str | None = None) -> np.ndarray:
    """The cube's centre in the TCP frame (ground truth)."""
    tcp_pos, tcp_rot = cell.tcp_pose(device)
    return tcp_rot.T @ (cell.cube_pose(cube_id)[0] - tcp_pos)


def _grip_yaw(cube_rot: np.ndarray) -> float:
    """A yaw that puts the fingers on two opposite faces, closest to 0 (mod 90 degrees)."""
    yaw = math.atan2(cube_rot[1, 0], cube_rot[0, 0])
    return (yaw + math.pi / 4) % (math.pi / 2) - math.pi / 4
